// sigrok session files (.sr), as PulseView and `sigrok-cli -o` save them: a
// zip archive (read with libzip) holding
//   version      "1" or "2"
//   metadata     an INI file; its [device 1] section gives capturefile
//                (logic-1), samplerate ("24 MHz"), unitsize (bytes a sample),
//                total probes, probeN=NAME for each enabled logic channel
//                (bit N−1 of a sample, whichever channels are enabled),
//                total analog and analogN=NAME
//   logic-1-1, logic-1-2, …   the logic samples, unitsize bytes each, little
//                endian, split in chunk files (version 1: one file, logic-1)
//   analog-1-N-1, analog-1-N-2, …   analog channel N's samples, float32 little
//                endian (volts), through the analog edges as a scope's are
// Read chunk by chunk in constant memory, every followed channel in step.
// Time is exact: sample i is at i / samplerate, in femtoseconds when the
// period is not a whole number of them. The channels are named as PulseView
// shows them, numbered N−1 (D0 is probe1).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <string>
#include <string_view>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/read/analog_edges.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {

// A zip archive's first bytes (a local file header).
inline bool is_zip(std::string_view head) { return head.substr(0, 4) == std::string_view("PK\x03\x04", 4); }

// Reads the session at `file`; throws InputError, located at the file (and
// the metadata's line), for anything that is not a sigrok session it reads.
void read_sigrok_session(const std::string& file, CaptureSink& sink, Warnings& warnings, const AnalogOptions& analog);
// The same from the archive's bytes in memory (a fuzzer's input, a test).
void read_sigrok_session_bytes(std::string_view bytes, const std::string& file, CaptureSink& sink, Warnings& warnings,
                               const AnalogOptions& analog);

}  // namespace servoscope
