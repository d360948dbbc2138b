#include "primshade/core/error.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "primshade/core/assert.hpp"

namespace primshade {

namespace {

// "file: first; second; ...": one readable line.
std::string joinStyleErrors(const std::string& file, const std::vector<std::string>& errors) {
    std::string message = file + ": ";
    for (std::size_t i = 0; i < errors.size(); ++i) {
        if (i > 0) {
            message += "; ";
        }
        message += errors[i];
    }
    return message;
}

}  // namespace

StyleError::StyleError(std::string file, std::vector<std::string> errors)
    : Error(joinStyleErrors(file, errors)), file_(std::move(file)), errors_(std::move(errors)) {}

namespace detail {

void preconditionFailed(const char* expression, const char* what, const char* file, int line) noexcept {
    std::fprintf(stderr, "primshade: precondition failed: %s (%s) at %s:%d\n", what, expression, file, line);
    std::fflush(stderr);
    std::abort();
}

}  // namespace detail

}  // namespace primshade
