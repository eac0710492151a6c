// libFuzzer target: the bytes as a preset file's text, read as load_preset reads it
// (parse_json, then parameters_from_json); a preset that loads must also round-trip.
#include "fuzz_target.hpp"

extern "C" int ANTHESIS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
    namespace io = anthesis::io;
    anthesis::Parameters params;
    try {
        const std::string source = "fuzz.json";
        params = io::parameters_from_json(
            io::parse_json(anthesis::fuzz::text_of(data, size), source), source);
    } catch (const io::PresetError&) {
        return 0;  // refused, as bad input should be
    }
    anthesis::fuzz::check_round_trip(params);
    return 0;
}
