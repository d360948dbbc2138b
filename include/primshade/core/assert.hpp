// PRIMSHADE_EXPECTS: the first of primshade's two error channels (docs/CONTRIBUTING.md,
// "Errors"). A documented precondition of a public function ("Precondition: ...") is a
// programmer error when broken: the check prints what failed, where, and aborts. User
// and I/O errors are never checked this way; they throw primshade::Error.
//
// The checks are compiled unless NDEBUG is defined: on in Debug builds and in the
// sanitizer preset (`asan`, which keeps them alive while ASan and UBSan run the whole
// suite), off in Release builds, where they cost nothing.
#pragma once

namespace primshade::detail {

// Prints "primshade: precondition failed: WHAT (EXPRESSION) at FILE:LINE" on stderr and aborts.
[[noreturn]] void preconditionFailed(const char* expression, const char* what, const char* file, int line) noexcept;

}  // namespace primshade::detail

#ifdef NDEBUG
#define PRIMSHADE_EXPECTS(condition, what) static_cast<void>(0)
#else
#define PRIMSHADE_EXPECTS(condition, what) \
    ((condition) ? static_cast<void>(0) : ::primshade::detail::preconditionFailed(#condition, what, __FILE__, __LINE__))
#endif
