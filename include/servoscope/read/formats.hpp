// The registry of capture formats: one reader per format, chosen from the
// file's first bytes (the extension only breaks ties).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/read/analog_edges.hpp"
#include "servoscope/read/byte_source.hpp"
#include "servoscope/read/capture.hpp"
#include "servoscope/read/pieces.hpp"
#include "servoscope/base/diagnostic.hpp"

namespace servoscope {

struct FormatInfo {
  std::string_view id;           // as given to --format
  std::string_view description;
  std::string_view extensions;   // for the listing only
};

const std::vector<FormatInfo>& known_formats();

// The format of a file whose first bytes are `head`; throws InputError when
// nothing matches.
std::string detect_format(const std::string& file, std::string_view head);

std::unique_ptr<Reader> make_reader(std::string_view format, const std::string& file, CaptureSink& sink,
                                    Warnings& warnings, const AnalogOptions& analog = {});

// How reports and messages name a capture: "-" (standard input) is "<stdin>".
inline std::string capture_name(const std::string& file) { return file == "-" ? "<stdin>" : file; }

// Reads `file` ("-": standard input, named <stdin>) in chunks through the
// reader of `format` ("" = detect) and returns the format used. Throws
// InputError for unreadable files.
// `progress`, when given, is told of each chunk of a file read as a stream.
// A regular file of at least `pieces.min_bytes` is read on `pieces.jobs`
// threads where its format allows (pieces.hpp), with the same result.
std::string read_capture(const std::string& file, std::string_view format, CaptureSink& sink, Warnings& warnings,
                         const AnalogOptions& analog = {}, ReadProgress* progress = nullptr,
                         const PieceOptions& pieces = {});

// The same from `source`; `file` names the input in messages. Detection sees
// at least the first 64 KiB (or all of a shorter input), however small the
// source's chunks.
// `live` (a stream with no end): the format is taken as soon as its header
// is in (a VCD's $enddefinitions, or 64 lines), not after 64 KiB, which a
// quiet logic analyser takes a minute to send; a format that needs the whole
// file (a zipped session, Saleae's binary) is refused with what to do instead.
std::string read_capture(ByteSource& source, const std::string& file, std::string_view format, CaptureSink& sink,
                         Warnings& warnings, const AnalogOptions& analog = {}, bool live = false);

// Throws InputError, saying what to do instead, when `file` (read whole by
// a watch) is in a format that a stream cannot be: a zipped sigrok session
// or a Saleae binary export. `format` "" = detected from its head.
void refuse_unstreamable(const std::string& file, std::string_view format);

}  // namespace servoscope
