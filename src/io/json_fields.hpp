// Internal to src/io: the strict JSON readers presets and scenes share. Every error is a
// PresetError "SOURCE: 'KEY': expected WHAT, got VALUE" (or "required field is missing",
// "unknown key (known here: …)").
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/parameter_ranges.hpp"
#include "io/preset.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace anthesis::io::fields {

using nlohmann::json;

inline std::string shown(const json& v) {
    std::string text = v.dump();
    if (text.size() > 60) {
        text = text.substr(0, 57) + "...";
    }
    return text;
}

[[noreturn]] inline void fail(const std::string& source, const std::string& key,
                              const std::string& expected, const json& got) {
    throw PresetError(source + ": '" + key + "': expected " + expected + ", got " + shown(got));
}

// The file's "version": one written by a newer Anthesis (a larger version) is refused with
// a message that says so and which version this one reads; anything else but `reads` is
// refused as a wrong value. `kind` is "preset" or "scene".
inline void check_version(const std::string& source, const json& version, int reads,
                          const std::string& kind) {
    if (version.is_number_integer() && version.get<long long>() > reads) {
        throw PresetError(source + ": 'version': this " + kind + " is from a newer Anthesis (" +
                          kind + " version " + std::to_string(version.get<long long>()) +
                          "); this Anthesis reads " + kind + " version " + std::to_string(reads) +
                          " (update Anthesis to open it)");
    }
    if (!version.is_number_integer() || version.get<long long>() != reads) {
        fail(source, "version", std::to_string(reads), version);
    }
}

inline std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
}

// "flowers" and 2 → "flowers[2]".
inline std::string element(const std::string& path, std::size_t index) {
    return path + "[" + std::to_string(index) + "]";
}

// Where reading JSON text stopped: the key path of the value being read ("(top level)" when
// none), its line and column (from 1, where the value starts) and its text. nlohmann's
// number overflow (a number too large for a double, 1e999) names neither key nor place, so
// the text is read again with this SAX handler, which follows only the path.
struct TextPlace {
    std::string key = "(top level)";
    std::size_t line = 1, column = 1;
    std::string token;
};

class PathFollower : public nlohmann::json_sax<json> {
  public:
    explicit PathFollower(const std::string& text) : text_(text) {}

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override {
        levels_.push_back({true, 0, {}});
        return true;
    }
    bool key(string_t& name) override {
        levels_.back().key = name;
        return true;
    }
    bool end_object() override {
        levels_.pop_back();
        return value();
    }
    bool start_array(std::size_t) override {
        levels_.push_back({false, 0, {}});
        return true;
    }
    bool end_array() override {
        levels_.pop_back();
        return value();
    }
    // `position` is the byte just past the token that failed.
    bool parse_error(std::size_t position, const std::string& last_token,
                     const nlohmann::detail::exception&) override {
        std::string path;
        for (const Level& l : levels_) {
            path = l.object ? join(path, l.key) : element(path, l.index);
        }
        if (!path.empty()) {
            place_.key = path;
        }
        place_.token = last_token;
        const std::size_t start =
            std::min(text_.size(), position - std::min(position, last_token.size()));
        const std::string_view before(text_.data(), start);
        place_.line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
        const std::size_t newline = before.rfind('\n');
        place_.column = start - (newline == std::string_view::npos ? 0 : newline + 1) + 1;
        return false;
    }

    const TextPlace& place() const { return place_; }

  private:
    struct Level {
        bool object;
        std::size_t index;  // in an array: the element being read
        std::string key;    // in an object: the key being read
    };
    bool value() {
        if (!levels_.empty() && !levels_.back().object) {
            ++levels_.back().index;
        }
        return true;
    }
    const std::string& text_;
    std::vector<Level> levels_;
    TextPlace place_;
};

inline TextPlace place_of_failure(const std::string& text) {
    PathFollower follower(text);
    (void)json::sax_parse(text, &follower);
    return follower.place();
}

// The fields of one JSON object: each read marks a key as known, and finish() reports any
// key that nobody read (a typo, or a field from another program).
class Fields {
  public:
    Fields(const json& object, std::string path, const std::string& source)
        : object_(object), path_(std::move(path)), source_(source) {
        if (!object_.is_object()) {
            fail(source_, path_.empty() ? "(top level)" : path_, "an object", object_);
        }
    }

    const json& require(const std::string& key) {
        seen_.insert(key);
        auto it = object_.find(key);
        if (it == object_.end()) {
            throw PresetError(source_ + ": '" + join(path_, key) + "': required field is missing");
        }
        return *it;
    }

    const json* optional(const std::string& key) {
        seen_.insert(key);
        auto it = object_.find(key);
        return it == object_.end() ? nullptr : &*it;
    }

    std::string key(const std::string& name) const { return join(path_, name); }
    const std::string& path() const { return path_; }

    void finish() const {
        for (auto it = object_.begin(); it != object_.end(); ++it) {
            if (seen_.count(it.key()) == 0) {
                std::string known;
                for (const std::string& k : seen_) {
                    known += (known.empty() ? "" : ", ") + k;
                }
                throw PresetError(source_ + ": '" + join(path_, it.key()) +
                                  "': unknown key (known here: " + known + ")");
            }
        }
    }

  private:
    const json& object_;
    std::string path_;
    const std::string& source_;
    std::set<std::string> seen_;
};

inline double read_number(const json& v, const std::string& key, const std::string& source) {
    if (!v.is_number()) {
        fail(source, key, "a number", v);
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) {
        fail(source, key, "a finite number", v);
    }
    return x;
}

inline int read_int(const json& v, const std::string& key, const std::string& source, int lo,
                    int hi) {
    const std::string expected = "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
    if (!v.is_number_integer() &&
        !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>())) {
        fail(source, key, expected, v);
    }
    const double x = v.get<double>();
    if (x < lo || x > hi) {
        fail(source, key, expected, v);
    }
    return static_cast<int>(x);
}

inline bool read_bool(const json& v, const std::string& key, const std::string& source) {
    if (!v.is_boolean()) {
        fail(source, key, "true or false", v);
    }
    return v.get<bool>();
}

inline std::string read_string(const json& v, const std::string& key, const std::string& source) {
    if (!v.is_string()) {
        fail(source, key, "a string", v);
    }
    return v.get<std::string>();
}

// A random seed: a non-negative integer.
inline std::uint64_t read_seed(const json& v, const std::string& key, const std::string& source) {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) {
        fail(source, key, "a non-negative integer", v);
    }
    return v.get<std::uint64_t>();
}

inline Vec3 read_vec3(const json& v, const std::string& key, const std::string& source) {
    if (!v.is_array() || v.size() != 3) {
        fail(source, key, "[x, y, z]", v);
    }
    Vec3 out;
    for (int k = 0; k < 3; ++k) {
        out[k] = read_number(v[static_cast<std::size_t>(k)], key + "[" + std::to_string(k) + "]",
                             source);
    }
    return out;
}

// A number in [lo, hi], or (lo, hi] with open_low.
inline double read_in(const json& v, const std::string& key, const std::string& source, double lo,
                      double hi, bool open_low = false) {
    const double x = read_number(v, key, source);
    if (x < lo || x > hi || (open_low && x == lo)) {
        char range[96];
        std::snprintf(range, sizeof range, "a number in %s%g, %g]", open_low ? "(" : "[", lo, hi);
        fail(source, key, range, v);
    }
    return x;
}

// Reads `key` into `out` if present, within [lo, hi] (or (lo, hi] with open_low).
inline void read_number_field(Fields& f, const std::string& key, const std::string& source,
                              double lo, double hi, double& out, bool open_low = false) {
    if (const json* v = f.optional(key)) {
        out = read_in(*v, f.key(key), source, lo, hi, open_low);
    }
}

// The same within one of the ranges of parameter_ranges.hpp.
inline double read_range(const json& v, const std::string& key, const std::string& source,
                         const ranges::Range& r) {
    return read_in(v, key, source, r.lo, r.hi, r.open_low);
}
inline int read_range(const json& v, const std::string& key, const std::string& source,
                      const ranges::IntRange& r) {
    return read_int(v, key, source, r.lo, r.hi);
}
inline void read_range_field(Fields& f, const std::string& key, const std::string& source,
                             const ranges::Range& r, double& out) {
    read_number_field(f, key, source, r.lo, r.hi, out, r.open_low);
}
inline void read_range_field(Fields& f, const std::string& key, const std::string& source,
                             const ranges::IntRange& r, int& out) {
    if (const json* v = f.optional(key)) {
        out = read_range(*v, f.key(key), source, r);
    }
}

inline void read_bool_field(Fields& f, const std::string& key, const std::string& source,
                            bool& out) {
    if (const json* v = f.optional(key)) {
        out = read_bool(*v, f.key(key), source);
    }
}

template <class Enum, std::size_t N>
Enum read_enum(const json& v, const std::string& key, const std::string& source,
               const std::array<std::pair<Enum, std::string_view>, N>& names) {
    std::string expected;
    for (const auto& [value, name] : names) {
        if (v.is_string() && v.get<std::string>() == name) {
            return value;
        }
        // Appended piece by piece: GCC 12 sees a false overlap (-Wrestrict) in a + chain.
        if (!expected.empty()) {
            expected += " or ";
        }
        expected += '"';
        expected.append(name);
        expected += '"';
    }
    fail(source, key, expected, v);
}

template <class Enum, std::size_t N>
std::string enum_name(Enum value, const std::array<std::pair<Enum, std::string_view>, N>& names) {
    for (const auto& [v, name] : names) {
        if (v == value) {
            return std::string(name);
        }
    }
    return {};
}

// Applies one "key.path=value" assignment to a document (`what` names the document in
// messages: "preset", "scene"). The key is dotted, and an array element is written
// name[index] (e.g. flowers[1].yaw); it must already exist, so typing errors are reported,
// not silently added. The value is read as JSON when it parses and as a string otherwise.
inline void assign(json& doc, const std::string& assignment, const std::string& source,
                   const std::string& what) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
        throw PresetError("--set '" + assignment +
                          "': expected KEY=VALUE, e.g. render.tessellation=64");
    }
    const std::string key = assignment.substr(0, eq);
    const std::string text = assignment.substr(eq + 1);
    auto missing = [&](const std::string& walked) {
        return PresetError(source + ": --set '" + key + "': no such key ('" + walked +
                           "' is not in the " + what + ")");
    };
    json* node = &doc;
    std::string walked;
    std::size_t start = 0;
    while (true) {
        const auto dot = key.find('.', start);
        const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
        // The name, then any [index] after it.
        const auto bracket = part.find('[');
        const std::string name = part.substr(0, bracket);
        walked = join(walked, name);
        if (name.empty() || !node->is_object() || !node->contains(name)) {
            throw missing(walked);
        }
        node = &(*node)[name];
        for (auto at = bracket; at != std::string::npos;) {
            const auto close = part.find(']', at);
            const std::string digits =
                close == std::string::npos ? "" : part.substr(at + 1, close - at - 1);
            walked += part.substr(at, close == std::string::npos ? close : close - at + 1);
            if (digits.empty() || digits.size() > 6 ||
                digits.find_first_not_of("0123456789") != std::string::npos || !node->is_array() ||
                std::stoul(digits) >= node->size()) {
                throw missing(walked);
            }
            node = &(*node)[std::stoul(digits)];
            at = close + 1 < part.size() ? close + 1 : std::string::npos;
            if (at != std::string::npos && part[at] != '[') {
                throw missing(walked + part.substr(at));
            }
        }
        if (dot == std::string::npos) {
            break;
        }
        start = dot + 1;
    }
    json value;
    try {
        value = json::parse(text);
    } catch (const json::parse_error&) {
        value = text;  // a bare word: a string value
        try {
            (void)value.dump();  // JSON text is UTF-8: a file could not hold the value
        } catch (const json::type_error&) {
            throw PresetError(source + ": --set '" + key + "': the value is not valid UTF-8");
        }
    } catch (const json::out_of_range&) {
        throw PresetError(source + ": --set '" + key + "': '" + text +
                          "' is out of range (larger than any number)");
    }
    *node = value;
}

}  // namespace anthesis::io::fields
