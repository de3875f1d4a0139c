#include "zip_library.hpp"

#include <dlfcn.h>

#include <mutex>

#include "servoscope/base/diagnostic.hpp"

#ifndef SERVOSCOPE_LIBZIP_SONAME
#define SERVOSCOPE_LIBZIP_SONAME "libzip.so.4"
#endif

namespace servoscope::zip {
namespace {

struct Loaded {
  Library lib{};
  std::string error;  // empty: loaded
};

template <class F>
void bind(void* handle, const char* name, F& f, std::string& error) {
  f = reinterpret_cast<F>(::dlsym(handle, name));
  if (!f && error.empty()) error = std::string("libzip has no ") + name;
}

Loaded load() {
  Loaded l;
  // the library the tool was built against (its SONAME, from CMake)
  void* h = ::dlopen(SERVOSCOPE_LIBZIP_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = ::dlerror();
    l.error = std::string("reading a sigrok session needs libzip (" SERVOSCOPE_LIBZIP_SONAME ", Debian's libzip4): ") +
              (why ? why : "not found");
    return l;
  }
  // (never closed: the pointers live as long as the process)
  std::string& e = l.error;
  bind(h, "zip_open", l.lib.open, e);
  bind(h, "zip_open_from_source", l.lib.open_from_source, e);
  bind(h, "zip_discard", l.lib.discard, e);
  bind(h, "zip_fopen", l.lib.fopen, e);
  bind(h, "zip_fread", l.lib.fread, e);
  bind(h, "zip_fclose", l.lib.fclose, e);
  bind(h, "zip_stat", l.lib.stat, e);
  bind(h, "zip_name_locate", l.lib.name_locate, e);
  bind(h, "zip_strerror", l.lib.strerror, e);
  bind(h, "zip_file_strerror", l.lib.file_strerror, e);
  bind(h, "zip_error_init", l.lib.error_init, e);
  bind(h, "zip_error_init_with_code", l.lib.error_init_with_code, e);
  bind(h, "zip_error_strerror", l.lib.error_strerror, e);
  bind(h, "zip_error_fini", l.lib.error_fini, e);
  bind(h, "zip_source_buffer_create", l.lib.source_buffer_create, e);
  bind(h, "zip_source_free", l.lib.source_free, e);
  return l;
}

}  // namespace

const Library& library(const std::string& file) {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load(); });
  if (!loaded.error.empty()) throw InputError({file, 0, 0}, loaded.error);
  return loaded.lib;
}

}  // namespace servoscope::zip
