// Whether reading in pieces on several threads (read/pieces.hpp) tells a
// sink exactly what the one-pass streaming read tells it: every callback,
// with its arguments, every warning and the error, in order. Shared by the
// property tests (tests/read/test_pieces.cpp) and the vcd and csv fuzzers.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace fuzz {

// Everything a sink was told, and the warnings and error, as text.
std::string read_log(std::string_view input, std::string_view format, unsigned jobs, std::size_t piece_bytes,
                     std::size_t stream_chunk);

// "" when two logs agree; else the first line where they differ.
std::string first_difference(const std::string& one_pass, const std::string& pieces);

// "" when both reads agree; else the first line where they differ.
std::string pieces_mismatch(std::string_view input, std::string_view format, unsigned jobs, std::size_t piece_bytes,
                            std::size_t stream_chunk = 4096);

}  // namespace fuzz
