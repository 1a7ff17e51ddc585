// A scratch folder for one test: <temp>/film_test_<prefix>_<pid>_<name>, created empty and removed with
// everything in it when the object goes out of scope. The pid keeps concurrent test processes apart.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace film::testing {

struct scratch_dir {
  std::filesystem::path path;
  scratch_dir(const std::string& prefix, const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("film_test_" + prefix + "_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;
};

}  // namespace film::testing
