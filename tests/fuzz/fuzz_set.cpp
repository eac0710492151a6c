// libFuzzer target: the bytes as "--set KEY=VALUE" assignments, one a line, applied to the
// built-in default preset as load_preset applies them (onto the whole document, defaults
// filled in), then validated; parameters that load must also round-trip.
#include "fuzz_target.hpp"

extern "C" int ANTHESIS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
    namespace io = anthesis::io;
    static const nlohmann::json defaults = io::parameters_to_json(io::parameters_from_json(
        io::parse_json(io::default_preset_text(), "built-in default preset"),
        "built-in default preset"));
    anthesis::Parameters params;
    try {
        nlohmann::json doc = defaults;
        for (const std::string& assignment :
             anthesis::fuzz::lines_of(anthesis::fuzz::text_of(data, size))) {
            io::apply_override(doc, assignment, "built-in default preset");
        }
        params = io::parameters_from_json(doc, "built-in default preset with --set");
    } catch (const io::PresetError&) {
        return 0;  // refused, as bad input should be
    }
    anthesis::fuzz::check_round_trip(params);
    return 0;
}
