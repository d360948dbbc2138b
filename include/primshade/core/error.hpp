// primshade::Error: the one exception type for user and I/O errors.
//
// Contract: thrown only at load boundaries (reading a style, a G-buffer, an image,
// preparing a frame), never inside a frame's per-pixel work. Programmer errors are
// assertions, not exceptions. The message is one readable line; `file` and `path`
// (a JSON path such as "layers[2].cutoff") are optional context.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace primshade {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A style file with one or more problems. what() joins them with "; "; errors()
// gives them one per entry, each already prefixed with its JSON path.
class StyleError : public Error {
public:
    StyleError(std::string file, std::vector<std::string> errors);
    const std::string& file() const noexcept { return file_; }
    const std::vector<std::string>& errors() const noexcept { return errors_; }

private:
    std::string file_;
    std::vector<std::string> errors_;
};

}  // namespace primshade
