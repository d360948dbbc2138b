// Style files, internal: the text helpers of style messages, the error list and the strict
// JSON reader (pass 1 of parseStyle: RFC 8259 with unique keys and a nesting limit) shared
// by style_read.cpp and style_write.cpp.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace primshade::style_json {

// Shortest text that reads back as the same double ("200", "0.01", "1e+100").
std::string formatNumber(double value);

// `text` as a JSON string literal (ill-formed bytes replaced, so it stays printable).
std::string jsonQuoted(std::string_view text);

// Path of a member: "layers[0]" + "light" = "layers[0].light"; the root path is "".
std::string memberPath(const std::string& path, std::string_view key);
std::string elementPath(const std::string& path, std::size_t index);
std::string displayPath(const std::string& path);  // "$" for the root

// The closest candidate when it is reasonably close (at most max(1, longer length / 3)
// edits away, ASCII case-insensitive, adjacent transpositions count one); else empty.
std::string closestMatch(std::string_view word, std::span<const std::string_view> candidates);

std::string joinNames(std::span<const std::string_view> names);  // "a, b, c"

// "a number", "an object", ... as in "expected a number, got a string".
std::string describeType(const nlohmann::json& value);

// At most this many problems are listed; the rest are summarised in one last entry, so
// that a large broken file still gives a readable message.
inline constexpr std::size_t kMaxReportedErrors = 100;

// Problems found so far: the first kMaxReportedErrors messages and a count of all, so that
// a file with a million bad keys cannot build a million messages.
class ErrorList {
public:
    void add(std::string message) {
        if (shown_.size() < kMaxReportedErrors) {
            shown_.push_back(std::move(message));
        }
        ++total_;
    }
    std::size_t total() const { return total_; }
    bool empty() const { return total_ == 0; }

    // The messages, plus "$: N more problems not shown" when some were dropped.
    std::vector<std::string> take() {
        std::vector<std::string> out = std::move(shown_);
        if (total_ > out.size()) {
            out.push_back("$: " + std::to_string(total_ - out.size()) + " more problems not shown");
        }
        shown_.clear();
        total_ = 0;
        return out;
    }

private:
    std::vector<std::string> shown_;
    std::size_t total_ = 0;
};

// Pass 1 of parseStyle: the JSON value of `text`, read strictly (no duplicate keys, at most
// limits::kMaxJsonDepth levels, at most limits::kMaxStyleFileBytes, no NUL byte, not
// empty). Throws StyleError naming `sourceName` for a lexical problem (one error with its
// byte, line and column); duplicate keys are returned in `errors` (the value keeps the
// first of each).
// `order`, when not null, receives the member names of the object at JSON path `orderedPath`
// in the file's order (nlohmann::json keeps them sorted).
nlohmann::json readStrictJson(std::string_view text, const std::string& sourceName, ErrorList& errors,
                              std::string_view orderedPath = {}, std::vector<std::string>* order = nullptr);

}  // namespace primshade::style_json
