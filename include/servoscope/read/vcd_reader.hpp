// VCD reader (IEEE 1364 §18), streaming, one pass, memory bounded by the
// longest line.
//
// Supported: $timescale 1/10/100 × s..fs (with or without a space); nested
// $scope (paths joined by dots); any $var type, one- and multi-character ids,
// ranges written apart ("[7:0]") or glued to the name; scalar changes 0 1 x z
// (also u w l h -), vectors bBITS ID of any width (left-extended per §18),
// reals rNUM ID; $dumpvars/$dumpon/$dumpoff/$dumpall sections; $comment
// anywhere; several changes on one line; several declarations of one id.
// Dialects met in practice: simavr 1.6 (no #0, initial x, duplicate names,
// no final time stamp), libsigrok (changes on the time stamp line, digit-only
// names, `r` values), Icarus Verilog (nested scopes, shared ids).
// Rejected with file:line:col: missing $enddefinitions, unknown ids, time
// going backwards, control bytes, malformed values, a file ending inside a
// section or in the middle of a change.
// Not supported: values wider than 64 bits are followed by their low 64 bits
// only; `$dumpports` (extended VCD) is rejected as unknown.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <memory>
#include <string>

#include "servoscope/read/capture.hpp"
#include "servoscope/base/diagnostic.hpp"

namespace servoscope {

std::unique_ptr<Reader> make_vcd_reader(std::string file, CaptureSink& sink, Warnings& warnings);

}  // namespace servoscope
