// The main of every test executable: GoogleTest's, but for how a run ends.
//
// ctest runs one test per process. A test that skipped itself (GTEST_SKIP) exits 77, which
// ctest reports as skipped (SKIP_RETURN_CODE in tests/CMakeLists.txt). Any failure exits 1,
// a failed SetUpTestSuite included: GoogleTest then prints its tests as "[  SKIPPED ]", and
// ctest's default pattern for that line would have reported a broken fixture as skipped.

#include <gtest/gtest.h>

namespace {
constexpr int kAllSkipped = 77;
}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (RUN_ALL_TESTS() != 0) return 1;
  const ::testing::UnitTest& run = *::testing::UnitTest::GetInstance();
  const bool all_skipped =
      run.test_to_run_count() > 0 && run.skipped_test_count() == run.test_to_run_count();
  return all_skipped ? kAllSkipped : 0;
}
