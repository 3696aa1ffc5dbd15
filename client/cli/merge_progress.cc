#include "client/cli/merge_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/cli/cli_errors.h"

namespace exomap::client {

MergeProgressDisplay::MergeProgressDisplay(std::ostream& out, bool tty,
                                           std::chrono::milliseconds interval)
    : out_(out), tty_(tty), interval_(interval) {}

void MergeProgressDisplay::Show(const MergeProgress& p) {
  if (tty_) {
    DrawBar(p);
  } else if (!p.done) {
    PrintLine(p);
  }
}

void MergeProgressDisplay::Finish() {
  if (drawn_) out_ << "\n" << std::flush;
  drawn_ = false;
}

void MergeProgressDisplay::DrawBar(const MergeProgress& p) {
  const int width = 30, filled = static_cast<int>(p.fraction * width + 0.5);
  out_ << "\r" << std::left << std::setw(13) << core::merge::MergeStageName(p.stage) << " [" << std::string(filled, '#')
       << std::string(width - filled, ' ') << "] " << p.keyframes_done << " keyframes, "
       << p.candidates << " candidates, " << p.inter_session_edges << " edges   " << std::flush;
  drawn_ = true;
}

// A line when the stage changed, or when `interval_` has passed since the last line.
void MergeProgressDisplay::PrintLine(const MergeProgress& p) {
  const auto now = std::chrono::steady_clock::now();
  const bool new_stage = p.stage != last_stage_;
  if (!new_stage && now - last_line_ < interval_) return;
  out_ << PlainProgressLine(p) << "\n" << std::flush;
  last_stage_ = p.stage;
  last_line_ = now;
}

std::string PlainProgressLine(const MergeProgress& p) {
  const int percent = static_cast<int>(std::lround(std::clamp(p.fraction, 0.0, 1.0) * 100));
  return std::string("merge: ") + core::merge::MergeStageName(p.stage) + " " + std::to_string(percent) + " %";
}

namespace {

// The outcome of a merge that has ended, as a line or as JSON, on stdout.
void PrintOutcome(const std::string& id, const MergeProgress& last, bool json) {
  const char* state = core::SessionStateName(last.state);
  if (json) {
    std::cout << nlohmann::json{{"session_id", id},
                                {"state", state},
                                {"reason", last.reason},
                                {"map_version", last.map_version},
                                {"inter_session_edges", last.inter_session_edges}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "merge: " << state << (last.reason.empty() ? "" : " (" + last.reason + ")");
  if (last.map_version > 0) std::cout << ", map version " << last.map_version;
  std::cout << ", " << last.inter_session_edges << " inter-session edges\n";
}

}  // namespace

int FollowMerge(ExomapClient& client, const std::string& id, bool json) {
  const bool shown = !json;
  MergeProgressDisplay display(std::cerr, isatty(fileno(stderr)) != 0);
  auto last = client.WatchSession(id, [&](const MergeProgress& p) {
    if (shown) display.Show(p);
  });
  display.Finish();
  if (!last.ok()) return Fail(last.status());
  PrintOutcome(id, *last, json);
  const bool in_map =
      last->state == core::SessionState::kMerged || last->state == core::SessionState::kDisconnected;
  return in_map ? 0 : 1;
}

}  // namespace exomap::client
