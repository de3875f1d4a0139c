// libFuzzer harness: sigrok sessions (.sr), through `check` as the CLI reads
// them (from a file: a zip is not streamed). Two kinds of input, by the
// first byte: a whole archive (libzip's reading of damaged zips, then the
// session reader), or the parts of one — metadata text, then after a NUL
// the logic samples, then after another the float32 samples of analog9 —
// which the harness stores in a fresh archive, so that mutations reach the
// metadata parser and the sample streams past the archive's checksums.
#include <zip.h>

#include <string>

#include "capture_harness.hpp"
#include "harness.hpp"
#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"

using namespace servoscope;

namespace {

// The session's parts stored (not deflated) in a new archive at `path`;
// false when libzip refuses.
bool build_session(const std::string& path, std::string_view parts) {
  const auto a = parts.find('\0');
  const std::string_view meta = parts.substr(0, a);
  const std::string_view rest = a == std::string_view::npos ? std::string_view() : parts.substr(a + 1);
  const auto b = rest.find('\0');
  const std::string_view logic = rest.substr(0, b);
  const std::string_view analog = b == std::string_view::npos ? std::string_view() : rest.substr(b + 1);
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) return false;
  auto add = [&](const char* name, std::string_view bytes) {
    zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    const zip_int64_t i = s ? zip_file_add(z, name, s, ZIP_FL_OVERWRITE) : -1;
    if (i < 0) zip_source_free(s);
    else zip_set_file_compression(z, static_cast<zip_uint64_t>(i), ZIP_CM_STORE, 0);
  };
  add("version", "2");
  add("metadata", meta);
  // the logic split in two chunk files, so that samples are cut across them
  add("logic-1-1", logic.substr(0, logic.size() / 2));
  add("logic-1-2", logic.substr(logic.size() / 2));
  if (!analog.empty()) add("analog-1-9-1", analog);
  return zip_close(z) == 0 || (zip_discard(z), false);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Spec spec = load_spec(fuzz::source_path("specs/hobby-servo-180.toml"));
  static constexpr const char* kSignals[] = {"", "0", "3", "D0", "A0", "PWM", "probe", "ch2"};
  const std::string_view input = fuzz::text(data, size);
  if (input.empty()) return 0;
  const std::string path = fuzz::scratch_file("session.sr", "");
  if (input[0] & 1) {
    fuzz::scratch_file("session.sr", input.substr(1));
  } else if (!build_session(path, input.substr(1))) {
    return 0;
  }
  fuzz::Chunks draw(input);
  AnalysisOptions o;
  o.spec = draw.draw() % 4 ? &spec : nullptr;
  o.signal = kSignals[draw.draw() % 8];
  o.max_violations = 20;
  std::vector<FileOutcome> outcomes(1);
  outcomes[0].file = path;
  try {
    outcomes[0].result = analyse(path, o);
  } catch (const InputError& e) {
    outcomes[0].error = e.what();
  }
  fuzz::write_reports(outcomes, o.spec, draw.draw());
  return 0;
}
