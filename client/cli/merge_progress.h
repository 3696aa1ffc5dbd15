#pragma once
// How the CLI shows a merge while it runs, for `upload --wait` and `sessions watch`: a bar
// redrawn in place with \r when stderr is a terminal, plain lines ("merge: registration
// 40 %") when it is a pipe or a file (CI logs, `2>&1 | tee`), so a log is never silent.

#include <chrono>
#include <optional>
#include <ostream>
#include <string>

#include "client/exomap_client.h"

namespace exomap::client {

// Draws merge progress on one stream.
class MergeProgressDisplay {
 public:
  // `tty` picks the bar; otherwise plain lines, one per stage change and at most one per
  // `interval` within a stage, never containing \r.
  MergeProgressDisplay(std::ostream& out, bool tty,
                       std::chrono::milliseconds interval = std::chrono::seconds(2));

  // Shows one update (the last one, done, is left to the caller's outcome line).
  void Show(const MergeProgress& p);

  // Ends the bar's line; call once after the last update.
  void Finish();

 private:
  void DrawBar(const MergeProgress& p);
  void PrintLine(const MergeProgress& p);

  std::ostream& out_;
  bool tty_;
  std::chrono::milliseconds interval_;
  bool drawn_ = false;
  std::optional<core::merge::MergeStage> last_stage_;  // none before the first line
  std::chrono::steady_clock::time_point last_line_;
};

// "merge: registration 40 %": the plain form of one update.
std::string PlainProgressLine(const MergeProgress& p);

// Follows session `id`'s merge until it has ended, showing progress on stderr unless
// `json`, then prints the outcome on stdout (a line, or JSON). A session already done is
// reported at once. Returns the exit status: 0 when the session is in the map (merged or
// disconnected), 1 otherwise (rejected, rolled back, or the watch failed).
int FollowMerge(ExomapClient& client, const std::string& id, bool json);

}  // namespace exomap::client
