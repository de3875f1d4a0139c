// Choosing the signal to measure: by name, dotted path, path suffix, bit of a
// vector ("PORTD[1]") or identifier code ("id:!"), exactly or else without
// case ("ch2" for "CH2"); by the instrument's channel number ("3", "CH3",
// "Channel 3": Saleae's Channel 3, a scope's CH3, Keysight's column "3");
// with no query, the only 1-bit signal. Declarations sharing an identifier
// are one signal.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <string>
#include <string_view>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {

struct SignalChoice {
  Probe probe;
  std::string display;  // "PORTD[1]", "tb.dut.clk"
};

// No query and several candidates: the error `analyse` resolves, for a file
// it can read twice, by scanning the channels for the one servo signal.
class AmbiguousSignal : public InputError {
 public:
  using InputError::InputError;
};

// The channel number in a name or a query as instruments and people write
// it: "3", "CH3", "ch 3", "Channel 3"; -1 for anything else.
int instrument_number(std::string_view name);

// Throws InputError (located at the file) listing the candidates (an
// AmbiguousSignal when there was no query) when the
// query matches none, several, or a signal that is not one bit.
SignalChoice select_signal(const CaptureHeader& header, const std::string& file, std::string_view query);

// Like select_signal, but the whole value of a signal of any width.
SignalChoice select_value(const CaptureHeader& header, const std::string& file, std::string_view query);

}  // namespace servoscope
