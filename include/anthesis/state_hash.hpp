// A fingerprint of the simulation's state, for determinism checks (as Box2D's determinism
// test does it): two runs agree bit for bit exactly when their hashes agree (up to FNV's
// collisions, which no test is going to meet by chance).
//
// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3), fed byte by byte
// with each value in a fixed order and a fixed byte order (least significant byte first,
// whatever the machine), so the same state gives the same hash on any platform:
//
// - an integer (int, std::size_t, bool) as 8 bytes of its value as a 64-bit integer;
// - a double as the 8 bytes of its IEEE-754 bit pattern (std::bit_cast): −0.0 and 0.0
//   differ, as does any last bit; nothing is rounded.
//
// state_hash(Flower) takes, in this order:
//   frame, time; the petal count, then for each petal in the flower's order: index;
//   its 16 control points (patch.p, row by row from the base, x y z each); its 16
//   velocities (x y z each); step_time; detached; time_held; the lag's entry count and
//   its entries (per point: length, width, curvature, opening); the genome's size and its
//   bytes; then the seed count, and for each seed its position (x y z) and radius.
// That is what a frame carries into the next (the physics model's state, the GA's lags
// and genome). Left out, as worked out from those or as diagnostics: base_angle_deg,
// progress, value, strain, colliding, ga_best and ga_mean, the collision pairs, gravity,
// the physics flag and the cost.
//
// state_hash(SceneFrame) takes frame, time, the flower count, each flower as above (in
// its own frame and coordinates, in scene order), then the contact count and each contact
// (flower, petal, other_flower, other).
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/scene_types.hpp"

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>

namespace anthesis {

// The running FNV-1a 64 hash.
class StateHasher {
  public:
    static constexpr std::uint64_t kOffsetBasis = 0xcbf29ce484222325ULL;
    static constexpr std::uint64_t kPrime = 0x100000001b3ULL;

    std::uint64_t value() const { return hash_; }

    void add_u64(std::uint64_t v) {
        for (int b = 0; b < 8; ++b) {
            hash_ ^= (v >> (8 * b)) & 0xffU;
            hash_ *= kPrime;
        }
    }
    void add_int(long long v) { add_u64(static_cast<std::uint64_t>(v)); }
    void add_double(double v) { add_u64(std::bit_cast<std::uint64_t>(v)); }
    void add_vec(const Vec3& v) {
        add_double(v.x());
        add_double(v.y());
        add_double(v.z());
    }

    void add(const PetalState& p) {
        add_int(p.index);
        for (const Vec3& q : p.patch.p) {
            add_vec(q);
        }
        for (const Vec3& v : p.velocity) {
            add_vec(v);
        }
        add_double(p.step_time);
        add_int(p.detached ? 1 : 0);
        add_int(p.time_held ? 1 : 0);
        add_int(static_cast<long long>(p.lag.size()));
        for (const auto& l : p.lag) {
            for (double d : l) {
                add_double(d);
            }
        }
        add_int(static_cast<long long>(p.genome.size()));
        for (std::uint8_t g : p.genome) {
            add_int(g);
        }
    }

    void add(const Flower& f) {
        add_int(f.frame);
        add_double(f.time);
        add_int(static_cast<long long>(f.petals.size()));
        for (const PetalState& p : f.petals) {
            add(p);
        }
        add_int(static_cast<long long>(f.seeds.size()));
        for (const Seed& s : f.seeds) {
            add_vec(s.position);
            add_double(s.radius);
        }
    }

    void add(const SceneFrame& f) {
        add_int(f.frame);
        add_double(f.time);
        add_int(static_cast<long long>(f.flowers.size()));
        for (const Flower& flower : f.flowers) {
            add(flower);
        }
        add_int(static_cast<long long>(f.contacts.size()));
        for (const SceneContact& c : f.contacts) {
            add_int(c.flower);
            add_int(c.petal);
            add_int(c.other_flower);
            add_int(c.other);
        }
    }

  private:
    std::uint64_t hash_ = kOffsetBasis;
};

inline std::uint64_t state_hash(const Flower& flower) {
    StateHasher h;
    h.add(flower);
    return h.value();
}

inline std::uint64_t state_hash(const SceneFrame& frame) {
    StateHasher h;
    h.add(frame);
    return h.value();
}

// 16 lower-case hex digits, as the front ends print it.
inline std::string hash_hex(std::uint64_t hash) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
}

// The line both front ends print: "state hash frame K: 0123456789abcdef".
inline std::string state_hash_line(int frame, std::uint64_t hash) {
    // (appended piece by piece: GCC 12 warns falsely on "…" + to_string)
    std::string line = "state hash frame ";
    line += std::to_string(frame);
    line += ": ";
    line += hash_hex(hash);
    return line;
}

}  // namespace anthesis
