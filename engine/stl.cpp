/// STL reading: binary or ASCII facets to a welded TriangleMesh.
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/errors.hpp"
#include "engine/triangle_mesh.hpp"

namespace ballast::engine {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw SceneError("cannot read STL file '" + path + "': " + reason);
}

std::uint32_t read_u32_le(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{u[0]} | std::uint32_t{u[1]} << 8 | std::uint32_t{u[2]} << 16 |
         std::uint32_t{u[3]} << 24;
}

/// Binary facets; trailing bytes after the announced facets are tolerated (some exporters pad).
std::vector<Vec3> parse_binary(const std::string& data, const std::string& path) {
  if (data.size() < 84) {
    fail(path,
         "truncated binary STL: " + std::to_string(data.size()) + " bytes, shorter than the 84-byte header");
  }
  const std::uint64_t count = read_u32_le(data.data() + 80);
  const std::uint64_t needed = 84 + 50 * count;
  if (data.size() < needed) {
    fail(path, "truncated binary STL: header announces " + std::to_string(count) + " facets (" +
                   std::to_string(needed) + " bytes) but the file has " + std::to_string(data.size()) +
                   " bytes");
  }
  std::vector<Vec3> corners;
  corners.reserve(3 * count);
  for (std::uint64_t f = 0; f < count; ++f) {
    const char* rec = data.data() + 84 + 50 * f + 12;  // skip the stored normal: it is not trusted
    for (int k = 0; k < 3; ++k) {
      Vec3 v;
      for (int a = 0; a < 3; ++a) v[a] = std::bit_cast<float>(read_u32_le(rec + 12 * k + 4 * a));
      corners.push_back(v);
    }
  }
  return corners;
}

/// Whitespace tokenizer that knows the line of each token, for error messages.
class Tokens {
 public:
  explicit Tokens(std::string_view s) : s_(s) {}
  /// Next token, empty at end of input.
  std::string_view next() {
    while (pos_ < s_.size() && is_space(s_[pos_])) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t begin = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
    token_line_ = line_;
    return s_.substr(begin, pos_ - begin);
  }
  /// Skips the rest of the current line (solid names may contain spaces).
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  int line() const { return token_line_; }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }
  std::string_view s_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string(...) here.
std::string quoted(std::string_view s) {
  std::string q(1, '\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x | 0x20) == (y | 0x20);  // keywords are letters only
         });
}

/// ASCII facets: `solid name / facet normal n n n / outer loop / vertex x y z (x3) / endloop / endfacet /
/// endsolid`, several solids allowed.
std::vector<Vec3> parse_ascii(const std::string& data, const std::string& path) {
  Tokens tok(data);
  auto malformed = [&](const std::string& what, std::string_view found) {
    fail(path, "malformed ASCII STL at line " + std::to_string(tok.line()) + ": expected " + what +
                   ", found " + (found.empty() ? std::string("end of file") : quoted(found)));
  };
  auto expect = [&](std::string_view word) {
    const std::string_view t = tok.next();
    if (!iequals(t, word)) malformed(quoted(word), t);
  };
  auto number = [&]() {
    std::string_view t = tok.next();
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars rejects a leading '+'
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
      malformed("a finite number", t);
    }
    return v;
  };

  std::vector<Vec3> corners;
  expect("solid");
  tok.skip_line();
  for (;;) {
    const std::string_view t = tok.next();
    if (iequals(t, "facet")) {
      expect("normal");
      for (int a = 0; a < 3; ++a) number();  // the stored normal is not trusted
      expect("outer");
      expect("loop");
      for (int k = 0; k < 3; ++k) {
        expect("vertex");
        Vec3 v;
        for (int a = 0; a < 3; ++a) v[a] = number();
        corners.push_back(v);
      }
      expect("endloop");
      expect("endfacet");
    } else if (iequals(t, "endsolid")) {
      tok.skip_line();
      const std::string_view after = tok.next();
      if (after.empty()) break;
      if (!iequals(after, "solid")) malformed(quoted("solid") + " or end of file", after);
      tok.skip_line();
    } else {
      malformed(quoted("facet") + " or " + quoted("endsolid"), t);
    }
  }
  return corners;
}

bool starts_with_solid(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  return data.size() - i >= 5 && iequals(std::string_view(data).substr(i, 5), "solid");
}

/// Control bytes never occur in ASCII STL but almost always in binary facets (zero bytes in floats).
bool has_binary_bytes(const std::string& data) {
  return std::any_of(data.begin(), data.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x09 || (u > 0x0d && u < 0x20);
  });
}

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    const std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full ^
                            static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/// Welds corners within `tol` of each other and drops degenerate and repeated triangles. Corners are visited
/// in file order and each joins the first earlier representative found (own cell first, then neighbours in a
/// fixed order), so the result does not depend on hashing order.
TriangleMesh weld(const std::vector<Vec3>& corners, const Vec3& lo, double tol) {
  // Cells much larger than `tol` mean a neighbour cell is probed only for corners within 2 tol of its face.
  const double cell = 1024.0 * tol;
  std::unordered_map<CellKey, std::uint32_t, CellHash> head;  // cell -> last representative in it
  head.reserve(corners.size());
  std::vector<std::uint32_t> chain;  // representative -> previous representative in the same cell
  std::vector<Vec3> reps;
  std::vector<std::uint32_t> corner_vertex(corners.size());
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  const double tol2 = tol * tol;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec3& p = corners[i];
    std::int64_t key[3];
    std::array<int, 2> steps[3];  // cell offsets to probe per axis, 0 first; 2 = none
    for (int a = 0; a < 3; ++a) {
      const double q = (p[a] - lo[a]) / cell;
      key[a] = static_cast<std::int64_t>(std::floor(q));
      const double into = (q - std::floor(q)) * cell;
      steps[a] = {0, into < 2.0 * tol ? -1 : (into > cell - 2.0 * tol ? 1 : 2)};
    }
    std::uint32_t found = kNone;
    for (int sx = 0; sx < 2 && found == kNone; ++sx) {
      for (int sy = 0; sy < 2 && found == kNone; ++sy) {
        for (int sz = 0; sz < 2 && found == kNone; ++sz) {
          if (steps[0][sx] == 2 || steps[1][sy] == 2 || steps[2][sz] == 2) continue;
          const auto it = head.find({key[0] + steps[0][sx], key[1] + steps[1][sy], key[2] + steps[2][sz]});
          for (std::uint32_t r = it == head.end() ? kNone : it->second; r != kNone; r = chain[r]) {
            if ((reps[r] - p).squaredNorm() <= tol2) {
              found = r;
              break;
            }
          }
        }
      }
    }
    if (found == kNone) {
      found = static_cast<std::uint32_t>(reps.size());
      reps.push_back(p);
      const auto [it, fresh] = head.try_emplace({key[0], key[1], key[2]}, found);
      chain.push_back(fresh ? kNone : it->second);
      it->second = found;
    }
    corner_vertex[i] = found;
  }

  // A triangle is degenerate when a corner lies within the weld tolerance of the line through the others.
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (std::size_t f = 0; 3 * f < corners.size(); ++f) {
    const std::array<std::uint32_t, 3> t{corner_vertex[3 * f], corner_vertex[3 * f + 1],
                                         corner_vertex[3 * f + 2]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const Vec3 &a = reps[t[0]], &b = reps[t[1]], &c = reps[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if ((b - a).cross(c - a).norm() <= tol * longest) continue;
    tris.push_back(t);
  }

  // Coincident copies of a face would double its contact force: keep the first of each vertex set.
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> sorted;
  sorted.reserve(tris.size());
  for (std::uint32_t i = 0; i < tris.size(); ++i) {
    auto s = tris[i];
    std::sort(s.begin(), s.end());
    sorted.emplace_back(s, i);
  }
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> keep(tris.size(), 1);
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first == sorted[i - 1].first) keep[sorted[i].second] = 0;
  }

  // Renumber the vertices still in use, in order of first appearance.
  TriangleMesh mesh;
  std::vector<std::uint32_t> remap(reps.size(), kNone);
  for (std::size_t i = 0; i < tris.size(); ++i) {
    if (!keep[i]) continue;
    auto t = tris[i];
    for (auto& v : t) {
      if (remap[v] == kNone) {
        remap[v] = static_cast<std::uint32_t>(mesh.vertices.size());
        mesh.vertices.push_back(reps[v]);
      }
      v = remap[v];
    }
    mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace

TriangleMesh read_stl(const std::string& path, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) fail(path, "scale must be positive and finite");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) fail(path, "cannot determine the file size");
  std::string data(static_cast<std::size_t>(size), '\0');
  if (!in.read(data.data(), size)) fail(path, "read error");

  // A binary header may also begin with "solid", so the exact binary size decides first; ASCII is tried
  // next, and a failed ASCII parse of a file full of control bytes is reported as a binary problem.
  const bool exact_binary =
      data.size() >= 84 && data.size() == 84 + 50 * std::uint64_t{read_u32_le(&data[80])};
  std::vector<Vec3> corners;
  if (!exact_binary && starts_with_solid(data)) {
    try {
      corners = parse_ascii(data, path);
    } catch (const SceneError&) {
      if (!has_binary_bytes(data)) throw;
      corners = parse_binary(data, path);
    }
  } else {
    corners = parse_binary(data, path);
  }
  if (corners.empty()) fail(path, "no facets");

  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    Vec3& p = corners[i];
    p *= scale;
    if (!p.allFinite()) fail(path, "non-finite coordinate in facet " + std::to_string(i / 3 + 1));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-9 * (hi - lo).norm();
  TriangleMesh mesh;
  if (tol > 0.0) mesh = weld(corners, lo, tol);
  if (mesh.triangles.empty()) {
    fail(path, "all " + std::to_string(corners.size() / 3) + " facets are degenerate");
  }
  return mesh;
}

}  // namespace ballast::engine
