#pragma once
// The one error type of isokit. Its message is written for users: it names the file, field or
// option at fault and what is wrong with it ("walnut.nrrd: field 'sizes': expected 3 values").
#include <stdexcept>
#include <string>

namespace isokit {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace isokit
