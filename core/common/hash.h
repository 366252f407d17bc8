#pragma once
// FNV-1a, 64 bit: the one hash of the project's identities (a problem's or a study's
// fingerprint) and of the per-row checksums of the optimiser's evaluation cache. Not
// cryptographic: it detects torn and damaged rows, not deliberate forgery.
#include <cstdint>
#include <cstdio>
#include <string>

namespace wedgeshift {

inline std::uint64_t Fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Fnv1a64 as 16 lower-case hex digits.
inline std::string Fnv1aHex(const std::string& s) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(Fnv1a64(s)));
  return buf;
}

}  // namespace wedgeshift
