#pragma once
// teleop-collect's words and screen (docs/dataset.md, "Collecting"): what the operator is
// asked in each phase, the progress bars, and the terminal's whole screen from a prompt and
// the counts. Pure: text out, no terminal, clock or file.

#include <cstddef>
#include <optional>
#include <string>

#include "teleop/collect/collector.hpp"

namespace teleop::collect {

/// What the operator is asked, in words ("CLOSE your hand in the power grasp now, ...").
std::string instruction(const Prompt& p);
/// "[####......]": `fraction` (clamped to 0..1) of `width` characters filled.
std::string progress_bar(double fraction, int width);
/// `s` rounded to tenths, in the project's number format ("1.5", "2").
std::string tenths_text(double s);

/// What the screen shows besides the prompt.
struct ScreenView {
  std::string operator_name;
  std::string dir;                  // the data set folder
  const Prompt* prompt = nullptr;   // not null
  const ProtocolConfig* protocol = nullptr;  // not null
  /// The hand's status when the tool drives one ("" before its first state); nullopt: none.
  std::optional<std::string> hand_status;
  std::size_t labels = 0, received = 0, refused = 0;  // labels, glove samples, not recorded
};

/// The terminal's screen: cleared and drawn from the top, lines ended by "\r\n" (the
/// terminal is raw).
std::string screen_text(const ScreenView& v);

}  // namespace teleop::collect
