// Shared by the mesh bad-input tests (mesh_bad_input_test.cpp: glTF, obj_bad_input_test.cpp):
// where their files go, and what a load that should fail did.
#pragma once

#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace prt::testing_bad_mesh {

inline std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/bad_mesh_" + name;
}

struct Failure {
  std::string file, field, reason;
  double seconds = 0;
};

template <typename F>
Failure failure_of(F&& load) {
  const auto t0 = std::chrono::steady_clock::now();
  Failure f;
  try {
    load();
    f.reason = "<loaded>";
  } catch (const InputError& e) {
    f = {e.file(), e.field(), e.reason()};
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

}  // namespace prt::testing_bad_mesh
