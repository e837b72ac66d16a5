#include "engine/particle_digest.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace shearlab::engine {

namespace {

class Fnv1a {
 public:
  template <class T>
  void add(const T& value) {
    unsigned char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    for (const unsigned char b : bytes) hash_ = (hash_ ^ b) * 0x100000001b3ull;
  }
  void add(const Vec3& v) {
    for (int a = 0; a < 3; ++a) add(v[a]);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace

std::string particle_digest(const std::vector<ParticleSpec>& particles) {
  Fnv1a h;
  h.add(static_cast<std::uint64_t>(particles.size()));
  for (const ParticleSpec& p : particles) {
    h.add(p.position);
    h.add(p.radius);
    h.add(p.density);
    h.add(p.rolling_friction);
    h.add(p.sphericity);
    h.add(p.velocity);
    h.add(p.angular_velocity);
    h.add(p.id);
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h.value()));
  return text;
}

}  // namespace shearlab::engine
