#include "pm/io/error.hpp"

namespace pm::io {
namespace {

std::string compose(const std::string& file, const std::string& place, const std::string& msg) {
  std::string s = file;
  if (!place.empty()) s += ":" + place;
  return s + ": " + msg;
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& place,
                       const std::string& message)
    : std::runtime_error(compose(file, place, message)),
      file_(file),
      place_(place),
      message_(message) {}

}  // namespace pm::io
