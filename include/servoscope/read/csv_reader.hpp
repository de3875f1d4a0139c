// Oscilloscope and logic-analyser CSV exports: one reader, a header parser
// per instrument dialect (csv_dialects.cpp), one streaming body parser.
//
// Dialects, detected from the first lines (--format overrides):
//   tek-tds    Tektronix TDS1000/2000/TBS1000: header in columns 1–3 of the
//              first rows, time and volts in 4–5, trailing comma; the PC
//              software's two-channel variant (columns 1–5 and 7–11).
//              Time = (i − Trigger Point) × Sample Interval. FFT/MATH exports
//              (Horizontal Units Hz) are rejected.
//   tek-mdo    Tektronix MDO/MSO/DPO/TBS1000C/4-5-6 Series: `Model,…` …
//              `TIME,CH1,CH2`; time rebuilt from Sample Interval (the TIME
//              column may repeat values) and the first row, or Zero Index.
//   rigol      DS1000Z `X,CH1,Start,Increment,`, the sequence-less variant,
//              DS1000E `Time,X(CH2),`, MSO5000 `CH1(V),t0 = …, tInc = …,`.
//   siglent    SDS1000X-E (`Sample Interval,CH1:…` prefixed fields) and the
//              scope-saved `Source,CH1,CH2` / `Second,Volt,Volt` header.
//   keysight   InfiniiVision `x-axis,1,2` / `second,Volt,Volt`; rows with
//              empty values (the last one often) are skipped with a warning.
//   picoscope  `Time,Channel A` / `(ms),(V)` / blank line; units per column
//              (µ as U+00B5 or U+03BC, m, n, k); `;` with decimal commas.
//   saleae     Logic 2 `Time [s],Channel 0,…` and Logic 1.x `Time[s], …`:
//              digital, one row per change.
//   sigrok     sigrok-cli CSV: `;` comments with `Samplerate:`, a row per
//              sample, optional time column: digital.
//   dsview     `; Sample rate:` / `Time(s), SCK, …`, change rows: digital.
//   generic    a header row naming the columns, time first (unit from the
//              name: time_ms, Time (us), t [s]; seconds by default).
//   ltspice    LTspice text export: tab separated, non-uniform time steps.
// Everywhere: CRLF, a UTF-8 BOM, trailing separators, leading spaces,
// quotes, `+` signs, engineering exponents. Where a header gives a sample
// interval time is rebuilt from it, and a data time column that disagrees by
// more than one interval at the end of the record is reported as a warning.
// Analog channels go through AnalogEdges; time ticks are picoseconds.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/read/analog_edges.hpp"
#include "servoscope/read/capture.hpp"
#include "servoscope/base/diagnostic.hpp"

namespace servoscope {

// The dialect of a CSV whose first lines are `head`, or "" if none fits.
std::string detect_csv_dialect(std::string_view head);
const std::vector<std::string_view>& csv_dialects();

std::unique_ptr<Reader> make_csv_reader(std::string dialect, std::string file, CaptureSink& sink, Warnings& warnings,
                                        const AnalogOptions& analog);

}  // namespace servoscope
