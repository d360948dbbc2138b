// Style files, pass 1: strict JSON (strict_json.hpp).
//
// StrictJsonReader, a SAX handler, builds the JSON value while enforcing what nlohmann::json
// does not: no duplicate keys, a nesting limit. nlohmann's strict parser already rejects
// comments, trailing commas, NaN/Infinity literals, numbers that overflow a double and
// ill-formed UTF-8. Lexical problems stop the read with one error giving the byte position;
// duplicate keys are collected.
#include "src/core/strict_json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::style_json {

using nlohmann::json;

// Shortest text that reads back as the same double ("200", "0.01", "1e+100").
std::string formatNumber(double value) {
    std::array<char, 64> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

std::string jsonQuoted(std::string_view text) {
    // dump() escapes control characters and quotes; replace keeps ill-formed bytes printable.
    return json(std::string(text)).dump(-1, ' ', false, json::error_handler_t::replace);
}

// Path of a member: "layers[0]" + "light" = "layers[0].light"; the root path is "".
std::string memberPath(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string elementPath(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

std::string displayPath(const std::string& path) { return path.empty() ? "$" : path; }

namespace {

char asciiLower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions), ASCII
// case-insensitive.
std::size_t editDistance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size();
    const std::size_t m = b.size();
    std::vector<std::size_t> d((n + 1) * (m + 1));
    const auto at = [m, &d](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
    for (std::size_t i = 0; i <= n; ++i) {
        at(i, 0) = i;
    }
    for (std::size_t j = 0; j <= m; ++j) {
        at(0, j) = j;
    }
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = asciiLower(a[i - 1]) == asciiLower(b[j - 1]) ? 0 : 1;
            std::size_t best = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
            if (i > 1 && j > 1 && asciiLower(a[i - 1]) == asciiLower(b[j - 2]) &&
                asciiLower(a[i - 2]) == asciiLower(b[j - 1])) {
                best = std::min(best, at(i - 2, j - 2) + 1);
            }
            at(i, j) = best;
        }
    }
    return at(n, m);
}

}  // namespace

// The closest candidate when it is reasonably close: at most max(1, longer length / 3)
// edits away. Empty when nothing is close.
std::string closestMatch(std::string_view word, std::span<const std::string_view> candidates) {
    if (word.size() > 64) {
        return {};
    }
    std::string best;
    std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
    for (const std::string_view candidate : candidates) {
        const std::size_t distance = editDistance(word, candidate);
        const std::size_t allowed = std::max<std::size_t>(1, std::max(word.size(), candidate.size()) / 3);
        if (distance <= allowed && distance < bestDistance) {
            best = std::string(candidate);
            bestDistance = distance;
        }
    }
    return best;
}

std::string joinNames(std::span<const std::string_view> names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) {
            text += ", ";
        }
        text += names[i];
    }
    return text;
}

// "a number", "an object", ... as in "expected a number, got a string".
std::string describeType(const json& value) {
    switch (value.type()) {
        case json::value_t::null: return "null";
        case json::value_t::object: return "an object";
        case json::value_t::array: return "an array";
        case json::value_t::string: return "a string";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
        case json::value_t::number_float: return "a number";
        case json::value_t::binary:
        case json::value_t::discarded: break;
    }
    return "an unsupported value";
}

// Problems found so far: the first kMaxReportedErrors messages and a count of all, so that

namespace {

// ---------------------------------------------------------------------------------------
// Pass 1: strict JSON

class StrictJsonReader {
public:
    StrictJsonReader(std::string_view input, std::string_view orderedPath, std::vector<std::string>* order)
        : input_(input), orderedPath_(orderedPath), order_(order) {}

    json& result() { return root_; }
    // Problems found while reading: a lexical one (then fatal() is true) or duplicate keys.
    ErrorList& errors() { return errors_; }
    bool fatal() const { return fatal_; }

    // nlohmann SAX interface.
    bool null() { return addScalar(json(nullptr)); }
    bool boolean(bool value) { return addScalar(json(value)); }
    bool number_integer(json::number_integer_t value) { return addScalar(json(value)); }
    bool number_unsigned(json::number_unsigned_t value) { return addScalar(json(value)); }
    bool number_float(json::number_float_t value, const std::string& /*text*/) { return addScalar(json(value)); }
    bool string(std::string& value) { return addScalar(json(std::move(value))); }
    bool binary(json::binary_t& /*value*/) { return addScalar(json(nullptr)); }  // not produced by JSON input

    bool start_object(std::size_t /*elements*/) { return startContainer(json::object()); }
    bool start_array(std::size_t /*elements*/) { return startContainer(json::array()); }
    bool end_object() { return endContainer(); }
    bool end_array() { return endContainer(); }

    bool key(std::string& name) {
        if (discardDepth_ > 0) {
            return true;
        }
        Frame& top = frames_.back();
        if (top.value->contains(name)) {
            errors_.add(displayPath(top.path) + ": duplicate key " + jsonQuoted(name) +
                        " (RFC 8259 objects need unique names)");
            discardNext_ = true;
            return true;
        }
        if (order_ != nullptr && top.value->is_object() && top.path == orderedPath_) {
            order_->push_back(name);
        }
        top.key = std::move(name);
        return true;
    }

    bool parse_error(std::size_t position, const std::string& /*lastToken*/, const nlohmann::detail::exception& ex) {
        std::string message = ex.what();
        if (ex.id == 406) {  // out_of_range.406: a number that overflows a double
            const auto quote = message.find('\'');
            const std::string number =
                quote == std::string::npos ? std::string() : message.substr(quote + 1, message.size() - quote - 2);
            message = number + " is not a finite number (it overflows a double)";
        } else {
            // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
            const auto colon = message.find(": ");
            const auto bracket = message.find("] ");
            if (colon != std::string::npos) {
                message = message.substr(colon + 2);
            } else if (bracket != std::string::npos) {
                message = message.substr(bracket + 2);
            }
        }
        fail(position, message);
        return false;
    }

private:
    struct Frame {
        json* value;       // the container being filled (owned by root_)
        std::string path;  // its JSON path
        std::string key;   // the member name just read (objects)
    };

    std::string childPath() const {
        const Frame& top = frames_.back();
        return top.value->is_array() ? elementPath(top.path, top.value->size()) : memberPath(top.path, top.key);
    }

    // Stores `value` in the container being read and returns where it went (nullptr: the
    // value is discarded, being a duplicate key's).
    json* place(json&& value) {
        if (discardNext_) {
            discardNext_ = false;
            return nullptr;
        }
        if (frames_.empty()) {
            root_ = std::move(value);
            return &root_;
        }
        Frame& top = frames_.back();
        if (top.value->is_array()) {
            top.value->push_back(std::move(value));
            return &top.value->back();
        }
        json& slot = (*top.value)[top.key];
        slot = std::move(value);
        top.key.clear();
        return &slot;
    }

    bool addScalar(json&& value) {
        if (discardDepth_ == 0) {
            place(std::move(value));
        }
        return true;
    }

    bool startContainer(json&& empty) {
        ++depth_;
        if (depth_ > limits::kMaxJsonDepth) {
            // The position is not passed here; report the nesting from the path.
            fatal_ = true;
            errors_ = ErrorList();
            errors_.add(displayPath(frames_.empty() ? std::string() : frames_.back().path) +
                        ": nesting is deeper than the limit of " + std::to_string(limits::kMaxJsonDepth) + " levels");
            return false;
        }
        if (discardDepth_ > 0) {
            ++discardDepth_;
            return true;
        }
        const bool discard = discardNext_;
        const std::string path = frames_.empty() || discard ? std::string() : childPath();
        json* slot = place(std::move(empty));
        if (slot == nullptr || discard) {
            discardDepth_ = 1;
            return true;
        }
        frames_.push_back({slot, path, {}});
        return true;
    }

    bool endContainer() {
        --depth_;
        if (discardDepth_ > 0) {
            --discardDepth_;
            return true;
        }
        frames_.pop_back();
        return true;
    }

    void fail(std::size_t position, const std::string& message) {
        // Line and column (1-based, in bytes) of the byte position, for editors.
        const std::size_t end = std::min(position, input_.size());
        std::size_t line = 1;
        std::size_t lineStart = 0;
        for (std::size_t i = 0; i < end; ++i) {
            if (input_[i] == '\n') {
                ++line;
                lineStart = i + 1;
            }
        }
        std::string where = "$";
        if (!frames_.empty() && discardDepth_ == 0) {
            const Frame& top = frames_.back();
            where = displayPath(top.key.empty() || top.value->is_array() ? top.path : memberPath(top.path, top.key));
        }
        fatal_ = true;
        errors_ = ErrorList();
        errors_.add(where + ": invalid JSON at byte " + std::to_string(position) + " (line " + std::to_string(line) +
                    ", column " + std::to_string(position - lineStart) + "): " + message);
    }

    std::string_view input_;
    std::string_view orderedPath_;     // the object whose member order is kept
    std::vector<std::string>* order_;  // where (null: none)
    json root_;
    std::vector<Frame> frames_;
    ErrorList errors_;
    std::size_t depth_ = 0;
    std::size_t discardDepth_ = 0;  // > 0 while skipping a duplicate key's container
    bool discardNext_ = false;      // the next value belongs to a duplicate key
    bool fatal_ = false;
};

}  // namespace

json readStrictJson(std::string_view text, const std::string& sourceName, ErrorList& errors,
                    std::string_view orderedPath, std::vector<std::string>* order) {
    if (text.size() > limits::kMaxStyleFileBytes) {
        throw StyleError(sourceName, {"$: the style is " + std::to_string(text.size()) +
                                      " bytes, more than the limit of " + std::to_string(limits::kMaxStyleFileBytes)});
    }
    // nlohmann takes a NUL byte for the end of the input; JSON text never holds one raw.
    if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
        throw StyleError(sourceName, {"$: invalid JSON at byte " + std::to_string(nul + 1) +
                                      ": a NUL byte (JSON text is UTF-8 without raw control characters)"});
    }
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        throw StyleError(sourceName,
                         {std::string("$: ") + (text.empty() ? "empty file" : "the file holds only white space") +
                          " (expected a JSON object such as {\"primshade_style\": 1, \"layers\": []})"});
    }
    StrictJsonReader reader(text, orderedPath, order);
    const bool parsed = json::sax_parse(text.begin(), text.end(), &reader, json::input_format_t::json,
                                        /*strict=*/true, /*ignore_comments=*/false);
    if (!parsed || reader.fatal()) {
        std::vector<std::string> messages = reader.errors().take();
        if (messages.empty()) {
            messages.emplace_back("$: invalid JSON");
        }
        throw StyleError(sourceName, std::move(messages));
    }
    errors = std::move(reader.errors());  // duplicate keys
    return std::move(reader.result());
}

}  // namespace primshade::style_json
