// A table of {value, name} pairs, read both ways: what the shapes, outlines and other
// named choices of the parameters are looked up by (presets, the panel).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace anthesis::detail {

// The name of `value`, or `fallback` where the table has none.
template <typename Enum, std::size_t N>
constexpr std::string_view name_in(const std::array<std::pair<Enum, std::string_view>, N>& table,
                                   Enum value, std::string_view fallback) {
    for (const auto& [v, name] : table) {
        if (v == value) {
            return name;
        }
    }
    return fallback;
}

// The value named `name`, or none.
template <typename Enum, std::size_t N>
constexpr std::optional<Enum> value_in(
    const std::array<std::pair<Enum, std::string_view>, N>& table, std::string_view name) {
    for (const auto& [v, n] : table) {
        if (n == name) {
            return v;
        }
    }
    return std::nullopt;
}

}  // namespace anthesis::detail
