// Internal to the read stage: libzip, loaded when a sigrok session is first
// opened. Linked to the tool, it came with libcrypto (libzip can encrypt),
// whose relocations cost every run of servoscope about 4 ms before main()
// — 40 % of its start — while only a `.sr` file needs either. These are
// libzip's own functions, through pointers of their own declared types.
#pragma once
#include <zip.h>

#include <string>

namespace servoscope::zip {

struct Library {
  decltype(&::zip_open) open;
  decltype(&::zip_open_from_source) open_from_source;
  decltype(&::zip_discard) discard;
  decltype(&::zip_fopen) fopen;
  decltype(&::zip_fread) fread;
  decltype(&::zip_fclose) fclose;
  decltype(&::zip_stat) stat;
  decltype(&::zip_name_locate) name_locate;
  decltype(&::zip_strerror) strerror;
  decltype(&::zip_file_strerror) file_strerror;
  decltype(&::zip_error_init) error_init;
  decltype(&::zip_error_init_with_code) error_init_with_code;
  decltype(&::zip_error_strerror) error_strerror;
  decltype(&::zip_error_fini) error_fini;
  decltype(&::zip_source_buffer_create) source_buffer_create;
  decltype(&::zip_source_free) source_free;
};

// The library, loaded on the first call (any thread); an InputError at
// `file` when it cannot be, naming the library and its package.
const Library& library(const std::string& file);

}  // namespace servoscope::zip
