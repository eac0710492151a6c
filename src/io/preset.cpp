#include "io/preset.hpp"

#include "anthesis/forward_difference.hpp"
#include "anthesis/parameter_ranges.hpp"
#include "io/atomic_file.hpp"
#include "io/json_fields.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <set>

extern "C" const char anthesis_default_preset[];

namespace anthesis::io {

using nlohmann::json;
using namespace fields;

const std::string& default_preset_text() {
    static const std::string text(anthesis_default_preset);
    return text;
}

json parse_json(const std::string& text, const std::string& source) {
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        // nlohmann's message ends with the byte offset and what it found there.
        std::string what = e.what();
        const auto colon = what.find("parse error");
        throw PresetError(source + ": not valid JSON (" +
                          (colon == std::string::npos ? what : what.substr(colon)) + ")");
    } catch (const json::out_of_range& e) {
        // A number too large for a double (1e400): nlohmann says only "number overflow
        // parsing '1e400'"; the key and the line are found by reading the text again.
        const TextPlace at = place_of_failure(text);
        if (at.token.empty()) {
            const std::string what = e.what();
            const auto overflow = what.find("number overflow");
            throw PresetError(source + ": not valid JSON (" +
                              (overflow == std::string::npos ? what : what.substr(overflow)) + ")");
        }
        std::string token = at.token;
        if (token.size() > 60) {
            token = token.substr(0, 57) + "...";
        }
        throw PresetError(source + ": '" + at.key + "': expected a finite number, got " + token +
                          " (out of range; line " + std::to_string(at.line) + ", column " +
                          std::to_string(at.column) + ")");
    }
}

void apply_override(json& doc, const std::string& assignment, const std::string& source) {
    assign(doc, assignment, source, "preset");
}

namespace {

void read_channel(Fields& parent, const std::string& name, const std::string& source,
                  const ranges::ChannelRange& limits, ChannelParams& out) {
    const json* v = parent.optional(name);
    if (v == nullptr) {
        return;
    }
    Fields f(*v, parent.key(name), source);
    read_range_field(f, "initial", source, limits.initial(), out.initial);
    read_range_field(f, "final", source, limits.final_value(), out.final_value);
    read_range_field(f, "rate", source, ranges::kChannelRate, out.rate);
    f.finish();
}

void read_spring_type(Fields& parent, const std::string& name, const std::string& source,
                      SpringTypeParams& out) {
    const json* v = parent.optional(name);
    if (v == nullptr) {
        return;
    }
    Fields f(*v, parent.key(name), source);
    if (const json* e = f.optional("enabled")) {
        out.enabled = read_bool(*e, f.key("enabled"), source);
    }
    if (const json* e = f.optional("stiffness")) {
        out.stiffness = read_range(*e, f.key("stiffness"), source, ranges::kSpringStiffness);
    }
    if (const json* e = f.optional("damping")) {
        out.damping = read_range(*e, f.key("damping"), source, ranges::kSpringDamping);
    }
    f.finish();
}

// An optional field naming one of `names` (a table of {value, name}); anything else fails
// naming the choices, e.g. '"implicit" or "symplectic"'.
template <typename Enum, std::size_t N>
void read_choice(Fields& f, const std::string& name, const std::string& source,
                 const std::array<std::pair<Enum, std::string_view>, N>& names, Enum& out) {
    const json* v = f.optional(name);
    if (v == nullptr) {
        return;
    }
    std::string expected;
    for (const auto& [value, text] : names) {
        if (v->is_string() && v->get<std::string>() == text) {
            out = value;
            return;
        }
        expected += (expected.empty() ? "\"" : " or \"") + std::string(text) + "\"";
    }
    fail(source, f.key(name), expected, *v);
}

template <typename Enum, std::size_t N>
std::string choice_name(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
    for (const auto& [v, text] : names) {
        if (v == value) {
            return std::string(text);
        }
    }
    return {};
}

void read_physics(const json& physics_json, const std::string& source, PhysicsParams& out) {
    Fields f(physics_json, "physics", source);
    read_bool_field(f, "enabled", source, out.enabled);
    read_choice(f, "integrator", source, kIntegratorNames, out.integrator);
    if (const json* v = f.optional("substeps")) {
        out.substeps = read_range(*v, f.key("substeps"), source, ranges::kSubsteps);
    }
    if (const json* v = f.optional("gravity")) {
        out.gravity = read_vec3(*v, f.key("gravity"), source);
        if (out.gravity.norm() > ranges::kGravityLength) {
            fail(source, f.key("gravity"), "a vector of length at most 1e5 cm/s^2", *v);
        }
    }
    read_range_field(f, "damping", source, ranges::kDamping, out.damping);
    read_range_field(f, "stretch_limit", source, ranges::kStretchLimit, out.stretch_limit);
    read_range_field(f, "hinge", source, ranges::kHinge, out.hinge);
    read_range_field(f, "mass_bias", source, ranges::kMassBias, out.mass_bias);
    if (const json* v = f.optional("springs")) {
        Fields springs(*v, f.key("springs"), source);
        read_spring_type(springs, "structural", source, out.structural);
        read_spring_type(springs, "shear", source, out.shear);
        read_spring_type(springs, "flexion", source, out.flexion);
        springs.finish();
    }
    if (const json* v = f.optional("growth_forces")) {
        Fields forces(*v, f.key("growth_forces"), source);
        for (std::size_t c = 0; c < kGrowthForceNames.size(); ++c) {
            read_bool_field(forces, std::string(kGrowthForceNames[c]), source,
                            out.growth_forces[c]);
        }
        forces.finish();
    }
    if (const json* v = f.optional("wilt")) {
        Fields w(*v, f.key("wilt"), source);
        read_bool_field(w, "enabled", source, out.wilt.enabled);
        read_range_field(w, "age", source, ranges::kWiltAge, out.wilt.age);
        read_range_field(w, "rate", source, ranges::kWiltRate, out.wilt.rate);
        read_range_field(w, "stiffness", source, ranges::kWiltLeft, out.wilt.stiffness);
        read_range_field(w, "curvature", source, ranges::kWiltLeft, out.wilt.curvature);
        w.finish();
    }
    if (const json* v = f.optional("fall")) {
        Fields fall(*v, f.key("fall"), source);
        read_bool_field(fall, "enabled", source, out.fall.enabled);
        read_range_field(fall, "age", source, ranges::kFallAge, out.fall.age);
        read_range_field(fall, "stagger", source, ranges::kFallStagger, out.fall.stagger);
        read_range_field(fall, "drag", source, ranges::kFallDrag, out.fall.drag);
        read_range_field(fall, "ground", source, ranges::kFallGround, out.fall.ground);
        read_range_field(fall, "friction", source, ranges::kFallFriction, out.fall.friction);
        fall.finish();
    }
    f.finish();
}

constexpr std::array<std::pair<Selection, std::string_view>, 2> kSelectionNames{{
    {Selection::Tournament, "tournament"},
    {Selection::Roulette, "roulette"},
}};

void read_collision(const json& collision_json, const std::string& source, CollisionParams& out) {
    Fields f(collision_json, "collision", source);
    read_bool_field(f, "enabled", source, out.enabled);
    if (const json* v = f.optional("response")) {
        out.response = read_enum(*v, f.key("response"), source, kResponseNames);
    }
    if (const json* v = f.optional("depth")) {
        out.depth = read_range(*v, f.key("depth"), source, ranges::kDepth);
    }
    if (const json* v = f.optional("leaf_steps")) {
        out.leaf_steps = read_range(*v, f.key("leaf_steps"), source, ranges::kLeafSteps);
    }
    read_range_field(f, "clearance", source, ranges::kClearance, out.clearance);
    read_range_field(f, "k1", source, ranges::kFitnessWeight, out.k1);
    read_range_field(f, "k2", source, ranges::kFitnessWeight, out.k2);
    read_range_field(f, "k3", source, ranges::kFitnessWeight, out.k3);
    read_range_field(f, "penalty", source, ranges::kPenalty, out.penalty);
    read_range_field(f, "catch_up", source, ranges::kCatchUp, out.catch_up);
    read_bool_field(f, "keep_genome", source, out.keep_genome);
    if (const json* v = f.optional("ga")) {
        Fields g(*v, f.key("ga"), source);
        if (const json* x = g.optional("population")) {
            out.ga.population = read_range(*x, g.key("population"), source, ranges::kPopulation);
        }
        if (const json* x = g.optional("generations")) {
            out.ga.generations = read_range(*x, g.key("generations"), source, ranges::kGenerations);
        }
        read_range_field(g, "crossover", source, ranges::kProbability, out.ga.crossover);
        read_range_field(g, "mutation", source, ranges::kProbability, out.ga.mutation);
        read_range_field(g, "opposite", source, ranges::kProbability, out.ga.opposite);
        if (const json* x = g.optional("selection")) {
            out.ga.selection = read_enum(*x, g.key("selection"), source, kSelectionNames);
        }
        if (const json* x = g.optional("tournament")) {
            out.ga.tournament = read_range(*x, g.key("tournament"), source, ranges::kTournament);
        }
        if (const json* x = g.optional("stall")) {
            out.ga.stall = read_range(*x, g.key("stall"), source, ranges::kStall);
        }
        if (const json* x = g.optional("tolerance")) {
            out.ga.tolerance = read_range(*x, g.key("tolerance"), source, ranges::kStallTolerance);
        }
        g.finish();
    }
    f.finish();
}

// A colour "#rrggbb" (either case), each channel k/255: what colour_hex() writes back.
Colour read_colour(const json& v, const std::string& key, const std::string& source) {
    auto digit = [](char c) {
        return c >= '0' && c <= '9'   ? c - '0'
               : c >= 'a' && c <= 'f' ? c - 'a' + 10
               : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                      : -1;
    };
    const std::string text = v.is_string() ? v.get<std::string>() : std::string();
    bool ok = text.size() == 7 && text[0] == '#';
    for (std::size_t i = 1; ok && i < 7; ++i) {
        ok = digit(text[i]) >= 0;
    }
    if (!ok) {
        fail(source, key, "a colour '#rrggbb'", v);
    }
    Colour out{};
    for (std::size_t c = 0; c < 3; ++c) {
        out[c] = (16 * digit(text[1 + 2 * c]) + digit(text[2 + 2 * c])) / 255.0;
    }
    return out;
}

void read_colour_field(Fields& f, const std::string& key, const std::string& source, Colour& out) {
    if (const json* v = f.optional(key)) {
        out = read_colour(*v, f.key(key), source);
    }
}

std::string colour_hex(const Colour& c) {
    char text[16];
    std::snprintf(text, sizeof text, "#%02x%02x%02x", colour_byte(c[0]), colour_byte(c[1]),
                  colour_byte(c[2]));
    return text;
}

void read_florets(Fields& centre, const std::string& source, FloretParams& out) {
    const json* v = centre.optional("florets");
    if (v == nullptr) {
        return;
    }
    Fields f(*v, centre.key("florets"), source);
    read_bool_field(f, "enabled", source, out.enabled);
    read_range_field(f, "start", source, ranges::kFloretStart, out.start);
    read_range_field(f, "duration", source, ranges::kFloretDuration, out.duration);
    read_range_field(f, "open_time", source, ranges::kFloretOpenTime, out.open_time);
    f.finish();
}

void read_stem(const json& stem_json, const std::string& source, StemParams& out) {
    Fields f(stem_json, "stem", source);
    read_bool_field(f, "enabled", source, out.enabled);
    read_channel(f, "length", source, ranges::kStemLength, out.length);
    read_range_field(f, "radius", source, ranges::kStemRadius, out.radius);
    read_range_field(f, "bend", source, ranges::kStemBend, out.bend_deg);
    f.finish();
}

void read_stamens(const json& stamens_json, const std::string& source, StamenParams& out) {
    Fields f(stamens_json, "stamens", source);
    read_bool_field(f, "enabled", source, out.enabled);
    read_range_field(f, "count", source, ranges::kStamens, out.count);
    read_range_field(f, "inner", source, ranges::kStamenRing, out.inner);
    read_range_field(f, "outer", source, ranges::kStamenRing, out.outer);
    if (out.inner > out.outer) {
        throw PresetError(source + ": 'stamens.inner': the ring's inner edge (" +
                          std::to_string(out.inner) + ") lies beyond its outer edge (" +
                          std::to_string(out.outer) + ")");
    }
    read_range_field(f, "length", source, ranges::kStamenLength, out.length);
    read_range_field(f, "spread", source, ranges::kStamenSpread, out.spread_deg);
    read_range_field(f, "filament", source, ranges::kFilamentRadius, out.filament);
    read_range_field(f, "anther", source, ranges::kAntherSize, out.anther);
    read_range_field(f, "pistil", source, ranges::kPistilHeight, out.pistil);
    read_bool_field(f, "versatile", source, out.versatile);
    f.finish();
}

json stamens_json(const StamenParams& s) {
    return {{"enabled", s.enabled},    {"count", s.count},   {"inner", s.inner},
            {"outer", s.outer},        {"length", s.length}, {"spread", s.spread_deg},
            {"filament", s.filament},  {"anther", s.anther}, {"pistil", s.pistil},
            {"versatile", s.versatile}};
}

void read_outline(Fields& petals, const std::string& source, PetalOutline& out) {
    const json* v = petals.optional("outline");
    if (v == nullptr) {
        return;
    }
    Fields f(*v, petals.key("outline"), source);
    read_choice(f, "kind", source, kOutlineNames, out.kind);
    read_range_field(f, "teeth", source, ranges::kOutlineTeeth, out.teeth);
    read_range_field(f, "depth", source, ranges::kOutlineDepth, out.depth);
    f.finish();
}

void read_variation(Fields& petals, const std::string& source, PetalVariation& out) {
    const json* v = petals.optional("variation");
    if (v == nullptr) {
        return;
    }
    Fields f(*v, petals.key("variation"), source);
    read_range_field(f, "length", source, ranges::kVariationLength, out.length);
    read_range_field(f, "twist", source, ranges::kVariationTwist, out.twist_deg);
    read_range_field(f, "droop", source, ranges::kVariationDroop, out.droop_deg);
    f.finish();
}

// What petals and sepals share: "shape" (a named shape brings `named`'s points unless the
// preset gives its own), "control_points" (required with shape 'user' where
// `user_needs_points`) and "growth", the five channels.
void read_organ(Fields& f, const std::string& source, BezierPatch (*named)(PetalShape),
                bool user_needs_points, PetalParams& out) {
    if (const json* v = f.optional("shape")) {
        std::string names;
        for (const auto& [shape, name] : kPetalShapeNames) {
            names += (names.empty() ? "" : ", ") + std::string(name);
        }
        if (!v->is_string() || !shape_from_name(v->get<std::string>())) {
            fail(source, f.key("shape"), "one of " + names, *v);
        }
        out.shape = *shape_from_name(v->get<std::string>());
        out.control_points = named(out.shape);
    }
    if (const json* cps = f.optional("control_points")) {
        const std::string key = f.key("control_points");
        if (!cps->is_array() || cps->size() != 16) {
            fail(source, key, "16 control points [x, y, z], row by row from the base", *cps);
        }
        for (std::size_t k = 0; k < 16; ++k) {
            out.control_points.p[k] =
                read_vec3((*cps)[k], key + "[" + std::to_string(k) + "]", source);
        }
    } else if (user_needs_points && out.shape == PetalShape::User) {
        throw PresetError(source + ": '" + f.key("control_points") +
                          "': required field is missing (shape 'user' has no points of its own)");
    }
    if (const json* growth_json = f.optional("growth")) {
        Fields growth(*growth_json, f.key("growth"), source);
        for (std::size_t c = 0; c < kPetalChannelNames.size(); ++c) {
            read_channel(growth, std::string(kPetalChannelNames[c]), source,
                         ranges::kPetalChannels[c], out.growth.channels[c]);
        }
        growth.finish();
    }
}

// The sepal whorl: its organ's keys as the petals' ("shape" brings sepal_shape()'s
// points), its placement and whether it is grown.
void read_sepals(const json& sepals_json, const std::string& source, SepalParams& out) {
    Fields f(sepals_json, "sepals", source);
    read_bool_field(f, "enabled", source, out.enabled);
    if (const json* v = f.optional("count")) {
        out.count = read_range(*v, f.key("count"), source, ranges::kSepals);
    }
    read_range_field(f, "nesting", source, ranges::kNesting, out.nesting);
    read_organ(f, source, sepal_shape, false, out);
    read_range_field(f, "turn", source, ranges::kSepalTurn, out.turn);
    read_range_field(f, "outset", source, ranges::kSepalOutset, out.outset);
    read_range_field(f, "drop", source, ranges::kSepalDrop, out.drop);
    f.finish();
}

void read_look(const json& look_json, const std::string& source, LookParams& out) {
    Fields f(look_json, "look", source);
    if (const json* v = f.optional("petal")) {
        Fields p(*v, f.key("petal"), source);
        read_colour_field(p, "base", source, out.petal.base);
        read_colour_field(p, "middle", source, out.petal.middle);
        read_colour_field(p, "tip", source, out.petal.tip);
        read_colour_field(p, "margin", source, out.petal.margin);
        read_colour_field(p, "eye", source, out.petal.eye);
        read_range_field(p, "eye_size", source, ranges::kEyeSize, out.petal.eye_size);
        read_range_field(p, "margin_width", source, ranges::kMarginWidth, out.petal.margin_width);
        read_range_field(p, "veins", source, ranges::kVeins, out.petal.veins);
        read_range_field(p, "translucency", source, ranges::kTranslucency, out.petal.translucency);
        read_range_field(p, "back", source, ranges::kBackPaler, out.petal.back);
        read_range_field(p, "hue_variation", source, ranges::kHueVariation,
                         out.petal.hue_variation);
        if (const json* m = p.optional("midrib")) {
            Fields mf(*m, p.key("midrib"), source);
            PetalMidrib& midrib = out.petal.midrib;
            read_colour_field(mf, "colour", source, midrib.colour);
            read_range_field(mf, "width", source, ranges::kMidribWidth, midrib.width);
            read_range_field(mf, "length", source, ranges::kMidribLength, midrib.length);
            mf.finish();
        }
        if (const json* b = p.optional("bud")) {
            Fields bf(*b, p.key("bud"), source);
            read_colour_field(bf, "colour", source, out.petal.bud.colour);
            read_range_field(bf, "amount", source, ranges::kBudAmount, out.petal.bud.amount);
            bf.finish();
        }
        if (const json* sp = p.optional("spots")) {
            Fields sf(*sp, p.key("spots"), source);
            PetalSpots& spots = out.petal.spots;
            read_range_field(sf, "count", source, ranges::kSpots, spots.count);
            read_colour_field(sf, "colour", source, spots.colour);
            read_range_field(sf, "size", source, ranges::kSpotSize, spots.size);
            read_range_field(sf, "from", source, ranges::kSpotExtent, spots.from);
            read_range_field(sf, "to", source, ranges::kSpotExtent, spots.to);
            if (!(spots.from < spots.to)) {
                throw PresetError(source + ": '" + sf.key("from") + "': the spots' band (" +
                                  std::to_string(spots.from) + " to " + std::to_string(spots.to) +
                                  ") must start before it ends");
            }
            read_range_field(sf, "spread", source, ranges::kSpotExtent, spots.spread);
            sf.finish();
        }
        p.finish();
    }
    if (const json* v = f.optional("florets")) {
        Fields fl(*v, f.key("florets"), source);
        read_colour_field(fl, "bud", source, out.florets.bud);
        read_colour_field(fl, "open", source, out.florets.open);
        read_colour_field(fl, "pollen", source, out.florets.pollen);
        read_colour_field(fl, "spent", source, out.florets.spent);
        fl.finish();
    }
    read_colour_field(f, "bract", source, out.bract);
    read_bool_field(f, "petaloid_sepals", source, out.petaloid_sepals);
    read_colour_field(f, "filament", source, out.filament);
    read_colour_field(f, "anther", source, out.anther);
    read_colour_field(f, "pistil", source, out.pistil);
    read_colour_field(f, "stem", source, out.stem);
    read_colour_field(f, "receptacle", source, out.receptacle);
    f.finish();
}

json collision_json(const CollisionParams& c) {
    return {{"enabled", c.enabled},
            {"response", enum_name(c.response, kResponseNames)},
            {"depth", c.depth},
            {"leaf_steps", c.leaf_steps},
            {"clearance", c.clearance},
            {"k1", c.k1},
            {"k2", c.k2},
            {"k3", c.k3},
            {"penalty", c.penalty},
            {"catch_up", c.catch_up},
            {"keep_genome", c.keep_genome},
            {"ga",
             {{"population", c.ga.population},
              {"generations", c.ga.generations},
              {"crossover", c.ga.crossover},
              {"mutation", c.ga.mutation},
              {"opposite", c.ga.opposite},
              {"selection", enum_name(c.ga.selection, kSelectionNames)},
              {"tournament", c.ga.tournament},
              {"stall", c.ga.stall},
              {"tolerance", c.ga.tolerance}}}};
}

json spring_type_json(const SpringTypeParams& s) {
    return {{"enabled", s.enabled}, {"stiffness", s.stiffness}, {"damping", s.damping}};
}

json physics_json(const PhysicsParams& p) {
    json forces = json::object();
    for (std::size_t c = 0; c < kGrowthForceNames.size(); ++c) {
        forces[std::string(kGrowthForceNames[c])] = p.growth_forces[c];
    }
    return {{"enabled", p.enabled},
            {"integrator", choice_name(kIntegratorNames, p.integrator)},
            {"substeps", p.substeps},
            {"gravity", {p.gravity.x(), p.gravity.y(), p.gravity.z()}},
            {"damping", p.damping},
            {"stretch_limit", p.stretch_limit},
            {"hinge", p.hinge},
            {"mass_bias", p.mass_bias},
            {"springs",
             {{"structural", spring_type_json(p.structural)},
              {"shear", spring_type_json(p.shear)},
              {"flexion", spring_type_json(p.flexion)}}},
            {"growth_forces", forces},
            {"wilt",
             {{"enabled", p.wilt.enabled},
              {"age", p.wilt.age},
              {"rate", p.wilt.rate},
              {"stiffness", p.wilt.stiffness},
              {"curvature", p.wilt.curvature}}},
            {"fall",
             {{"enabled", p.fall.enabled},
              {"age", p.fall.age},
              {"stagger", p.fall.stagger},
              {"drag", p.fall.drag},
              {"ground", p.fall.ground},
              {"friction", p.fall.friction}}}};
}

json channel_json(const ChannelParams& c) {
    return {{"initial", c.initial}, {"final", c.final_value}, {"rate", c.rate}};
}

json florets_json(const FloretParams& f) {
    return {{"enabled", f.enabled},
            {"start", f.start},
            {"duration", f.duration},
            {"open_time", f.open_time}};
}

json stem_json(const StemParams& s) {
    return {{"enabled", s.enabled},
            {"length", channel_json(s.length)},
            {"radius", s.radius},
            {"bend", s.bend_deg}};
}

json sepals_json(const SepalParams& s) {
    json cps = json::array();
    for (const Vec3& q : s.control_points.p) {
        cps.push_back({q.x(), q.y(), q.z()});
    }
    json growth = json::object();
    for (std::size_t c = 0; c < kPetalChannelNames.size(); ++c) {
        growth[std::string(kPetalChannelNames[c])] = channel_json(s.growth.channels[c]);
    }
    return json{{"enabled", s.enabled},
                {"count", s.count},
                {"shape", std::string(shape_name(s.shape))},
                {"nesting", s.nesting},
                {"control_points", cps},
                {"growth", growth},
                {"turn", s.turn},
                {"outset", s.outset},
                {"drop", s.drop}};
}

json look_json(const LookParams& l) {
    const PetalLook& p = l.petal;
    const FloretLook& f = l.florets;
    return {{"petal",
             {{"base", colour_hex(p.base)},
              {"middle", colour_hex(p.middle)},
              {"tip", colour_hex(p.tip)},
              {"margin", colour_hex(p.margin)},
              {"eye", colour_hex(p.eye)},
              {"eye_size", p.eye_size},
              {"margin_width", p.margin_width},
              {"veins", p.veins},
              {"translucency", p.translucency},
              {"back", p.back},
              {"hue_variation", p.hue_variation},
              {"midrib",
               {{"colour", colour_hex(p.midrib.colour)},
                {"width", p.midrib.width},
                {"length", p.midrib.length}}},
              {"bud", {{"colour", colour_hex(p.bud.colour)}, {"amount", p.bud.amount}}},
              {"spots",
               {{"count", p.spots.count},
                {"colour", colour_hex(p.spots.colour)},
                {"size", p.spots.size},
                {"from", p.spots.from},
                {"to", p.spots.to},
                {"spread", p.spots.spread}}}}},
            {"florets",
             {{"bud", colour_hex(f.bud)},
              {"open", colour_hex(f.open)},
              {"pollen", colour_hex(f.pollen)},
              {"spent", colour_hex(f.spent)}}},
            {"bract", colour_hex(l.bract)},
            {"petaloid_sepals", l.petaloid_sepals},
            {"filament", colour_hex(l.filament)},
            {"anther", colour_hex(l.anther)},
            {"pistil", colour_hex(l.pistil)},
            {"stem", colour_hex(l.stem)},
            {"receptacle", colour_hex(l.receptacle)}};
}

}  // namespace

Parameters parameters_from_json(const json& doc, const std::string& source) {
    Parameters params;
    Fields top(doc, "", source);
    const json& version = top.require("version");
    check_version(source, version, kPresetVersion, "preset");
    if (const json* v = top.optional("description")) {
        if (!v->is_string()) {
            fail(source, "description", "a string", *v);
        }
        params.description = v->get<std::string>();
    }
    if (const json* v = top.optional("seed")) {
        params.seed = read_seed(*v, "seed", source);
    }

    if (const json* anim_json = top.optional("animation")) {
        Fields anim(*anim_json, "animation", source);
        if (const json* v = anim.optional("frames")) {
            params.animation.frames = read_range(*v, anim.key("frames"), source, ranges::kFrames);
        }
        if (const json* v = anim.optional("interval")) {
            params.animation.interval =
                read_range(*v, anim.key("interval"), source, ranges::kInterval);
        }
        if (const json* v = anim.optional("history")) {
            const int history = read_range(*v, anim.key("history"), source, ranges::kHistory);
            if (history != 0 && history < ranges::kHistoryLeast) {
                fail(source, anim.key("history"),
                     "0 (keep every frame) or an integer in " +
                         std::to_string(ranges::kHistoryLeast) + ".." +
                         std::to_string(ranges::kHistory.hi) + " (the bud and the frame shown)",
                     *v);
            }
            params.animation.history = history;
        }
        anim.finish();
    }

    if (const json* petals_json = top.optional("petals")) {
        Fields petals(*petals_json, "petals", source);
        if (const json* v = petals.optional("count")) {
            params.petal.count = read_range(*v, petals.key("count"), source, ranges::kPetals);
        }
        if (const json* v = petals.optional("nesting")) {
            params.petal.nesting = read_range(*v, petals.key("nesting"), source, ranges::kNesting);
        }
        read_organ(petals, source, petal_shape, true, params.petal);
        read_outline(petals, source, params.petal.outline);
        read_variation(petals, source, params.petal.variation);
        petals.finish();
    }

    if (const json* centre_json = top.optional("centre")) {
        Fields centre(*centre_json, "centre", source);
        if (const json* v = centre.optional("seeds")) {
            params.centre.seeds = read_range(*v, centre.key("seeds"), source, ranges::kSeeds);
        }
        if (const json* growth_json = centre.optional("growth")) {
            Fields growth(*growth_json, centre.key("growth"), source);
            for (std::size_t c = 0; c < kCentreChannelNames.size(); ++c) {
                read_channel(growth, std::string(kCentreChannelNames[c]), source,
                             ranges::kCentreChannels[c], params.centre.channels[c]);
            }
            growth.finish();
        }
        read_florets(centre, source, params.centre.florets);
        centre.finish();
    }

    if (const json* render_json = top.optional("render")) {
        Fields render(*render_json, "render", source);
        read_choice(render, "look", source, kRenderLookNames, params.render.look);
        if (const json* v = render.optional("tessellation")) {
            params.render.tessellation =
                read_int(*v, render.key("tessellation"), source, kMinSteps, kMaxSteps);
        }
        if (const json* v = render.optional("control_net")) {
            params.render.control_net = read_bool(*v, render.key("control_net"), source);
        }
        if (const json* v = render.optional("control_points")) {
            params.render.control_points = read_bool(*v, render.key("control_points"), source);
        }
        render.finish();
    }
    if (const json* v = top.optional("physics")) {
        read_physics(*v, source, params.physics);
    }
    if (const json* v = top.optional("collision")) {
        read_collision(*v, source, params.collision);
    }
    if (const json* v = top.optional("stamens")) {
        read_stamens(*v, source, params.stamens);
    }
    if (const json* v = top.optional("stem")) {
        read_stem(*v, source, params.stem);
    }
    if (const json* v = top.optional("look")) {
        read_look(*v, source, params.look);
    }
    if (const json* v = top.optional("sepals")) {
        read_sepals(*v, source, params.sepals);
    }
    top.finish();
    return params;
}

json parameters_to_json(const Parameters& params) {
    json cps = json::array();
    for (const Vec3& q : params.petal.control_points.p) {
        cps.push_back({q.x(), q.y(), q.z()});
    }
    json petal_growth = json::object();
    for (std::size_t c = 0; c < kPetalChannelNames.size(); ++c) {
        petal_growth[std::string(kPetalChannelNames[c])] =
            channel_json(params.petal.growth.channels[c]);
    }
    json centre_growth = json::object();
    for (std::size_t c = 0; c < kCentreChannelNames.size(); ++c) {
        centre_growth[std::string(kCentreChannelNames[c])] =
            channel_json(params.centre.channels[c]);
    }
    return json{{"version", kPresetVersion},
                {"description", params.description},
                {"seed", params.seed},
                {"animation",
                 {{"frames", params.animation.frames},
                  {"interval", params.animation.interval},
                  {"history", params.animation.history}}},
                {"petals",
                 {{"count", params.petal.count},
                  {"shape", std::string(shape_name(params.petal.shape))},
                  {"nesting", params.petal.nesting},
                  {"control_points", cps},
                  {"growth", petal_growth},
                  {"outline",
                   {{"kind", choice_name(kOutlineNames, params.petal.outline.kind)},
                    {"teeth", params.petal.outline.teeth},
                    {"depth", params.petal.outline.depth}}},
                  {"variation",
                   {{"length", params.petal.variation.length},
                    {"twist", params.petal.variation.twist_deg},
                    {"droop", params.petal.variation.droop_deg}}}}},
                {"centre",
                 {{"seeds", params.centre.seeds},
                  {"growth", centre_growth},
                  {"florets", florets_json(params.centre.florets)}}},
                {"render",
                 {{"look", choice_name(kRenderLookNames, params.render.look)},
                  {"tessellation", params.render.tessellation},
                  {"control_net", params.render.control_net},
                  {"control_points", params.render.control_points}}},
                {"physics", physics_json(params.physics)},
                {"collision", collision_json(params.collision)},
                {"stem", stem_json(params.stem)},
                {"stamens", stamens_json(params.stamens)},
                {"look", look_json(params.look)},
                {"sepals", sepals_json(params.sepals)}};
}

void save_preset(const std::string& path, const Parameters& params) {
    write_file_atomically(path, parameters_to_json(params).dump(2) + "\n");
}

Parameters load_preset(const std::string& path, const std::vector<std::string>& overrides) {
    std::string source = path.empty() ? "built-in default preset" : path;
    std::string text;
    if (path.empty()) {
        text = default_preset_text();
    } else {
        try {
            text = read_file(path);
        } catch (const IoError& e) {
            throw PresetError(e.what());
        }
    }
    // Check the file itself first, so an error names the file and not an override.
    const Parameters from_file = parameters_from_json(parse_json(text, source), source);
    if (overrides.empty()) {
        return from_file;
    }
    // Overrides apply to the complete document (every field, defaults filled in), so any
    // known key can be set even where the file leaves it out, and unknown keys are refused.
    json doc = parameters_to_json(from_file);
    for (const std::string& assignment : overrides) {
        apply_override(doc, assignment, source);
    }
    return parameters_from_json(doc, source + " with --set");
}

}  // namespace anthesis::io
