#include "core/io/g2o.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/missing_data.h"

namespace exomap::core {
namespace {

const char kSmallGraph[] =
    "# a comment\n"
    "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
    "\n"
    "VERTEX_SE3:QUAT 1 1.5 -2.25 0.125 0.1 0.2 0.3 0.9\n"
    "VERTEX_SE3:QUAT 7 3 4 5 0 0 0.7071067811865476 0.7071067811865476\n"
    "EDGE_SE3:QUAT 0 1 1.5 -2.25 0.125 0 0 0 1 "
    "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21\n"
    "EDGE_SE3:QUAT 1 7 0.1 0.2 0.3 0 0 0 1 "
    "100 0 0 0 0 0 100 0 0 0 0 100 0 0 0 400 0 0 400 0 400\n"
    "FIX 0 7\n";

StatusOr<G2oGraph> Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseG2o(in, "graph.g2o");
}

TEST(G2oTest, ParsesVerticesEdgesAndFix) {
  StatusOr<G2oGraph> graph = Parse(kSmallGraph);
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  ASSERT_EQ(graph->vertices.size(), 3u);
  ASSERT_EQ(graph->edges.size(), 2u);
  EXPECT_EQ(graph->vertex_lines, (std::vector<int>{2, 4, 5}));
  EXPECT_EQ(graph->edge_lines, (std::vector<int>{6, 7}));
  EXPECT_EQ(graph->fixed_vertex_ids, (std::vector<int64_t>{0, 7}));

  const Vertex& v1 = graph->vertices[1];
  EXPECT_EQ(v1.id, 1);
  EXPECT_EQ(v1.T_m_b.translation, Eigen::Vector3d(1.5, -2.25, 0.125));
  // Kept as read, not normalised (the validator reports non-unit quaternions).
  EXPECT_EQ(v1.T_m_b.rotation.x(), 0.1);
  EXPECT_EQ(v1.T_m_b.rotation.y(), 0.2);
  EXPECT_EQ(v1.T_m_b.rotation.z(), 0.3);
  EXPECT_EQ(v1.T_m_b.rotation.w(), 0.9);

  const Edge& e0 = graph->edges[0];
  EXPECT_EQ(e0.kind, EdgeKind::kOdometry);
  EXPECT_EQ(graph->edges[1].kind, EdgeKind::kLoop);
  // Upper triangle row by row: row 0 holds 1..6, row 1 holds 7..11, ..., (5,5) is 21.
  EXPECT_EQ(e0.information(0, 0), 1);
  EXPECT_EQ(e0.information(0, 5), 6);
  EXPECT_EQ(e0.information(1, 1), 7);
  EXPECT_EQ(e0.information(1, 2), 8);
  EXPECT_EQ(e0.information(2, 1), 8);
  EXPECT_EQ(e0.information(4, 5), 20);
  EXPECT_EQ(e0.information(5, 4), 20);
  EXPECT_EQ(e0.information(5, 5), 21);
  EXPECT_EQ(e0.information, e0.information.transpose());
  EXPECT_EQ(graph->edges[1].information(3, 3), 400);
}

TEST(G2oTest, WriteThenParseIsExact) {
  StatusOr<G2oGraph> graph = Parse(kSmallGraph);
  ASSERT_TRUE(graph.ok());
  // Values that do not survive a short decimal form.
  graph->vertices[1].T_m_b.translation.x() = 0.1 + 0.2;
  graph->vertices[2].T_m_b.rotation.w() = 1.0 / 3.0;
  graph->edges[0].information(2, 3) = graph->edges[0].information(3, 2) = 1e-300;
  std::ostringstream out;
  WriteG2o(out, graph->vertices, graph->edges);
  StatusOr<G2oGraph> again = Parse(out.str());
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->vertices, graph->vertices);
  EXPECT_EQ(again->edges, graph->edges);

  std::ostringstream out2;
  WriteG2o(out2, again->vertices, again->edges);
  EXPECT_EQ(out2.str(), out.str()) << "writing is not deterministic";
}

TEST(G2oTest, AcceptsCrLfAndTabs) {
  StatusOr<G2oGraph> graph = Parse("VERTEX_SE3:QUAT\t3 1 2 3 0 0 0 1\r\n");
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  EXPECT_EQ(graph->vertices[0].id, 3);
}

struct BadCase {
  std::string text;
  std::string expected_prefix;  // "graph.g2o:LINE:"
  std::string expected_word;    // a word of the explanation
};

TEST(G2oTest, EachSyntaxErrorNamesItsLine) {
  const std::string ok_vertex = "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n";
  const std::string info = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  const std::vector<BadCase> cases = {
      {ok_vertex + "VERTEX_SE2 1 0 0 0\n", "graph.g2o:2:", "VERTEX_SE2"},
      {ok_vertex + "\n# c\nVERTEX_SE3:QUAT 1 0 0 0 0 0 1\n", "graph.g2o:4:", "found 7"},
      {ok_vertex + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1 5\n", "graph.g2o:2:", "found 9"},
      {ok_vertex + "VERTEX_SE3:QUAT x 0 0 0 0 0 0 1\n", "graph.g2o:2:", "'x'"},
      {ok_vertex + "VERTEX_SE3:QUAT 1.5 0 0 0 0 0 0 1\n", "graph.g2o:2:", "'1.5'"},
      {ok_vertex + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1abc\n", "graph.g2o:2:", "'1abc'"},
      {ok_vertex + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1" + info + " 1\n", "graph.g2o:2:", "found 31"},
      {ok_vertex + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0\n", "graph.g2o:2:", "found 11"},
      {ok_vertex + ok_vertex + "EDGE_SE3:QUAT 0 1 0 0 zero 0 0 0 1" + info + "\n",
       "graph.g2o:3:", "'zero'"},
      {ok_vertex + "EDGE_SE3:QUAT 0 one 0 0 0 0 0 0 1" + info + "\n", "graph.g2o:2:", "'one'"},
      {ok_vertex + "FIX\n", "graph.g2o:2:", "FIX"},
      {ok_vertex + "FIX 0 a\n", "graph.g2o:2:", "'a'"},
  };
  for (const BadCase& c : cases) {
    StatusOr<G2oGraph> graph = Parse(c.text);
    ASSERT_FALSE(graph.ok()) << c.text;
    EXPECT_EQ(graph.status().code(), StatusCode::kInvalidArgument);
    const std::string& message = graph.status().message();
    EXPECT_EQ(message.rfind(c.expected_prefix, 0), 0u) << message;
    EXPECT_NE(message.find(c.expected_word), std::string::npos) << message;
  }
}

TEST(G2oTest, DoesNotCheckGraphConsistency) {
  // An edge to an unknown vertex is syntactically fine; validation happens elsewhere.
  StatusOr<G2oGraph> graph =
      Parse("EDGE_SE3:QUAT 5 9 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  EXPECT_TRUE(graph->vertices.empty());
  EXPECT_EQ(graph->edges.size(), 1u);
}

TEST(G2oTest, ParsesTheParkingGarageBenchmark) {
  const std::filesystem::path path = exomap::testing::RealData() / "pose_graphs/parking-garage.g2o";
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  std::ifstream in(path);
  StatusOr<G2oGraph> graph = ParseG2o(in, path.filename().string());
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  EXPECT_EQ(graph->vertices.size(), 1661u);
  EXPECT_EQ(graph->edges.size(), 6275u);
}

}  // namespace
}  // namespace exomap::core
