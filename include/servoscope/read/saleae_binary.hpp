// Saleae Logic 2 binary export (Saleae's "Binary Export Format", versions 0
// and 1): one channel a file, digital_N.bin or analog_N.bin, the channel
// number N from the file's name ("Channel N", as Logic 2 names it). Little
// endian; a 16-byte header "<SALEAE>", int32 version, int32 type (0 digital,
// 1 analog), then
//   digital v0  uint32 initial_state, double begin_time, double end_time,
//               uint64 n, n × double transition_time
//   digital v1  uint64 chunk_count, and a chunk each: uint32 initial_state,
//               double sample_rate, double begin_time, double end_time,
//               uint64 n, n × double transition_time (a gap between chunks
//               is no data: the level is unknown there)
//   analog v0   double begin_time, uint64 sample_rate, uint64 downsample,
//               uint64 n, n × float volts
//   analog v1   uint64 waveform_count, and a waveform each: double
//               begin_time, double trigger_time, double sample_rate, int64
//               downsample, uint64 n, n × float volts
// Read as it streams (a pipe too), in constant memory; times in picoseconds.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <memory>
#include <string>
#include <string_view>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/read/analog_edges.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {

inline bool is_saleae_binary(std::string_view head) { return head.substr(0, 8) == "<SALEAE>"; }
std::unique_ptr<Reader> make_saleae_binary_reader(std::string file, CaptureSink& sink, Warnings& warnings,
                                                  const AnalogOptions& analog);

}  // namespace servoscope
