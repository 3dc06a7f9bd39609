// 3MF reader on libzip (the OPC package, read from its central directory and
// inflated in chunks) and expat (the model XML, parsed as a stream). Follows
// the 3MF Core Specification 1.2: the model part named by _rels/.rels
// (3D/3dmodel.model when there is none), <model unit>, <resources> <object>
// <mesh> <vertices>/<triangles> and <components> with their transforms,
// <build> <item objectid transform>; components and items may name another
// model part with the production extension's p:path (Bambu Studio, OrcaSlicer).
// Every build item is instantiated with its transform, components expanded
// recursively, and all meshes merged into one, in millimetres.
//
// Hostile input is bounded by counting while streaming: the declared sizes of
// the model parts (checked before anything is inflated), the bytes actually
// inflated, the triangles and vertices stored, and the expanded counts of the
// build (computed on the object graph, cycles and depth checked, before any
// triangle is copied).
#include <expat.h>
#include <zip.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "curvy/io/detail/reader_util.hpp"
#include "curvy/io/detail/threemf.hpp"
#include "curvy/io/mesh_io.hpp"
#include "curvy/mesh/validate.hpp"

namespace curvy {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kCoreNs = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02";
constexpr std::string_view kProductionNs = "http://schemas.microsoft.com/3dmanufacturing/production/2015/06";
constexpr std::string_view kModelRelType = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel";
constexpr std::string_view kDefaultModelPart = "3d/3dmodel.model";
constexpr XML_Char kNsSep = '|';
constexpr int kMaxComponentDepth = 32;
/// _rels/.rels is a few hundred bytes in real packages.
constexpr uint64_t kMaxRelsBytes = 1u << 20;
constexpr size_t kChunk = 1u << 16;

const char* k3mfHint = "the file is damaged or not a 3MF file; re-export it";
const char* kLimitHint = "raise the limit with --max-triangles N (or --set model.max_triangles=N) if the file is trusted";

/// Affine 3x4 transform, m[row][col] with column 3 the translation, applied to
/// column vectors. 3MF writes "m00 m01 m02 m10 m11 m12 m20 m21 m22 m30 m31 m32"
/// for row vectors (p' = p M, Core spec 3.3), so m[r][c] = M[c][r].
struct Affine {
  double m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  static Affine from_3mf(const double v[12]) {
    Affine a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) a.m[r][c] = v[3 * c + r];
    return a;
  }
  Vec3d apply(const Vec3d& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
  }
  /// outer * this (this applied first).
  Affine then_outer(const Affine& outer) const {
    Affine r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) {
        double s = (j == 3) ? outer.m[i][3] : 0.0;
        for (int k = 0; k < 3; ++k) s += outer.m[i][k] * m[k][j];
        r.m[i][j] = s;
      }
    return r;
  }
};

uint64_t sat_add(uint64_t a, uint64_t b) {
  return a > std::numeric_limits<uint64_t>::max() - b ? std::numeric_limits<uint64_t>::max() : a + b;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

/// A part name as the package's zip directory knows it: no leading '/', case folded
/// (OPC part names compare case-insensitively).
std::string part_key(std::string_view name) {
  while (!name.empty() && name.front() == '/') name.remove_prefix(1);
  return lower(name);
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Cut for messages: attribute values can be megabytes long.
std::string cut_quoted(std::string_view s) {
  constexpr size_t kMax = 40;
  return "'" + std::string(s.substr(0, kMax)) + (s.size() > kMax ? "...'" : "'");
}

bool xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/// Parses one number filling [b, e) (XML whitespace around it allowed); false
/// unless it is a finite number.
bool parse_number(const char* b, const char* e, double& out) {
  while (b < e && xml_space(*b)) ++b;
  while (e > b && xml_space(e[-1])) --e;
  if (b < e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  if (r.ptr != e || b == e) return false;
  if (r.ec == std::errc::result_out_of_range) out = std::strtod(std::string(b, e).c_str(), nullptr);
  else if (r.ec != std::errc()) return false;
  return std::isfinite(out);
}

bool parse_index(const char* s, uint64_t& out) {
  const char* e = s + std::strlen(s);
  while (s < e && xml_space(*s)) ++s;
  while (e > s && xml_space(e[-1])) --e;
  const auto r = std::from_chars(s, e, out);
  return s != e && r.ec == std::errc() && r.ptr == e;
}

/// A reference to an object: by id, in the part `part` (a part_key; empty: the
/// part holding the reference), placed by `t`.
struct Ref {
  std::string part;
  uint64_t id = 0;
  Affine t;
  size_t line = 0;
};

struct Object {
  uint64_t id = 0;
  size_t line = 0;
  bool printable = true;  ///< type model or solidsupport (support, surface, other: skipped)
  bool has_mesh = false, has_components = false;
  std::vector<Vec3d> vertices;  ///< in millimetres (the part's unit applied)
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<Ref> components;
  // The expansion, memoised (0 not visited, 1 on the current path, 2 done).
  int state = 0;
  uint64_t tris = 0, verts = 0, instances = 0;
};

struct Part {
  std::string name;  ///< as in the package (for messages)
  std::deque<Object> objects;
  std::unordered_map<uint64_t, size_t> by_id;
  std::vector<Ref> items;  ///< the build (root part only)
};

/// Limits shared by every part of one package.
struct Budget {
  size_t max_triangles = 0;  ///< 0: no limit
  uint64_t xml_bytes = 0, stored_tris = 0, stored_verts = 0;
  uint64_t max_xml_bytes() const {
    if (!max_triangles) return std::numeric_limits<uint64_t>::max();
    return uint64_t(kMaxModelBytesPerTriangle * double(max_triangles));
  }
  /// Vertices beyond three per allowed triangle can only be unused.
  uint64_t max_vertices() const {
    return max_triangles ? 3 * uint64_t(max_triangles) + 3 : std::numeric_limits<uint64_t>::max();
  }
};

std::string too_many(uint64_t n, size_t limit) {
  return "the model holds at least " + std::to_string(n) + " triangles (components expanded), more than the limit of " +
         std::to_string(limit) + " triangles";
}

/// A failure found inside an expat callback: kept until the parser has returned
/// (exceptions must not unwind through expat's C frames).
struct Pending {
  std::string where, what, hint;
};

/// Streams one model part into a Part (Core spec 3-4).
class ModelParser {
 public:
  ModelParser(Part& part, Budget& budget, bool root) : part_(part), budget_(budget), root_(root) {
    parser_ = XML_ParserCreateNS(nullptr, kNsSep);
    if (!parser_) throw std::bad_alloc();
    XML_SetUserData(parser_, this);
    XML_SetElementHandler(parser_, &ModelParser::on_start, &ModelParser::on_end);
    // OPC forbids DTDs (Part 2, 8.1.4): refusing them rules out entity expansion.
    XML_SetStartDoctypeDeclHandler(parser_, &ModelParser::on_doctype);
  }
  ModelParser(const ModelParser&) = delete;
  ModelParser& operator=(const ModelParser&) = delete;
  ~ModelParser() { XML_ParserFree(parser_); }

  /// Feeds the next chunk; throws Error(BadInput) on the first problem.
  void feed(const fs::path& file, const char* data, size_t n, bool final) {
    if (XML_Parse(parser_, data, static_cast<int>(n), final ? XML_TRUE : XML_FALSE) == XML_STATUS_OK) {
      if (final && !saw_model_) io_detail::fail(file, part_.name, "the model part is empty (no <model> element)", k3mfHint);
      return;
    }
    if (pending_) io_detail::fail(file, pending_->where, pending_->what, pending_->hint);
    io_detail::fail(file, where(),
                    std::string("the model XML is not well-formed: ") + XML_ErrorString(XML_GetErrorCode(parser_)),
                    k3mfHint);
  }

 private:
  enum class Kind { Unknown, Model, Resources, Object, Mesh, Vertices, Vertex, Triangles, Triangle, Components, Component, Build, Item };

  std::string where() const {
    return part_.name + " line " + std::to_string(XML_GetCurrentLineNumber(parser_));
  }
  void stop(std::string what, std::string hint = k3mfHint) {
    if (!pending_) pending_ = Pending{where(), std::move(what), std::move(hint)};
    XML_StopParser(parser_, XML_FALSE);
  }

  static void on_doctype(void* self, const XML_Char*, const XML_Char*, const XML_Char*, int) {
    static_cast<ModelParser*>(self)->stop("the model part has a DTD (<!DOCTYPE>), which 3MF forbids");
  }
  static void on_start(void* self, const XML_Char* name, const XML_Char** attrs) {
    static_cast<ModelParser*>(self)->start(name, attrs);
  }
  static void on_end(void* self, const XML_Char*) {
    auto* p = static_cast<ModelParser*>(self);
    if (!p->stack_.empty()) p->stack_.pop_back();
  }

  /// The attribute `local` in no namespace (or in `ns`), or nullptr.
  static const char* attr(const XML_Char** attrs, std::string_view local, std::string_view ns = {}) {
    for (const XML_Char** a = attrs; *a; a += 2) {
      const std::string_view n = a[0];
      if (ns.empty() ? n == local
                     : (n.size() == ns.size() + 1 + local.size() && n.starts_with(ns) && n[ns.size()] == kNsSep &&
                        n.ends_with(local)))
        return a[1];
    }
    return nullptr;
  }

  bool number_attr(const XML_Char** attrs, const char* key, const char* element, double& out) {
    const char* v = attr(attrs, key);
    if (!v) {
      stop(std::string("a <") + element + "> has no " + key + " attribute");
      return false;
    }
    if (!parse_number(v, v + std::strlen(v), out)) {
      stop(std::string("a <") + element + "> has " + key + "=" + cut_quoted(v) + ", not a finite number");
      return false;
    }
    return true;
  }

  bool index_attr(const XML_Char** attrs, const char* key, const char* element, uint64_t& out) {
    const char* v = attr(attrs, key);
    if (!v) {
      stop(std::string("a <") + element + "> has no " + key + " attribute");
      return false;
    }
    if (!parse_index(v, out)) {
      stop(std::string("a <") + element + "> has " + key + "=" + cut_quoted(v) + ", not a non-negative integer");
      return false;
    }
    return true;
  }

  /// transform="12 numbers" (identity when absent).
  bool transform_attr(const XML_Char** attrs, const char* element, Affine& out) {
    const char* v = attr(attrs, "transform");
    if (!v) return true;
    double m[12];
    const char* p = v;
    const char* end = v + std::strlen(v);
    for (double& x : m) {
      while (p < end && xml_space(*p)) ++p;
      const char* b = p;
      while (p < end && !xml_space(*p)) ++p;
      if (!parse_number(b, p, x)) {
        stop(std::string("a <") + element + "> has transform=" + cut_quoted(v) + ", not 12 finite numbers");
        return false;
      }
    }
    while (p < end && xml_space(*p)) ++p;
    if (p != end) {
      stop(std::string("a <") + element + "> has transform=" + cut_quoted(v) + ", more than 12 numbers");
      return false;
    }
    // The translation is in the part's unit (the rest is unitless).
    for (int k = 9; k < 12; ++k) m[k] *= unit_mm_;
    out = Affine::from_3mf(m);
    return true;
  }

  bool reference(const XML_Char** attrs, const char* element, Ref& r) {
    if (!index_attr(attrs, "objectid", element, r.id) || !transform_attr(attrs, element, r.t)) return false;
    if (const char* path = attr(attrs, "path", kProductionNs)) r.part = part_key(path);
    r.line = size_t(XML_GetCurrentLineNumber(parser_));
    return true;
  }

  void start(const XML_Char* name, const XML_Char** attrs) {
    std::string_view n = name, ns;
    if (const size_t s = n.rfind(kNsSep); s != std::string_view::npos) ns = n.substr(0, s), n = n.substr(s + 1);
    const bool core = ns.empty() || ns == kCoreNs;
    const Kind parent = stack_.empty() ? Kind::Unknown : stack_.back();
    Kind k = Kind::Unknown;
    if (stack_.empty()) {
      if (!core || n != "model") return stop("the root element is <" + std::string(n.substr(0, 40)) + ">, not <model>");
      k = Kind::Model;
      saw_model_ = true;
      if (const char* u = attr(attrs, "unit")) {
        static const std::map<std::string_view, double> units = {{"micron", 0.001}, {"millimeter", 1.0},
                                                                 {"centimeter", 10.0}, {"inch", 25.4},
                                                                 {"foot", 304.8}, {"meter", 1000.0}};
        const auto it = units.find(u);
        if (it == units.end())
          return stop("<model unit=" + cut_quoted(u) + "> is not a 3MF unit (micron, millimeter, centimeter, inch, foot, meter)");
        unit_mm_ = it->second;
      }
    } else if (core) {
      switch (parent) {
        case Kind::Model:
          if (n == "resources") k = Kind::Resources;
          else if (n == "build") k = Kind::Build;
          break;
        case Kind::Resources:
          if (n == "object") k = start_object(attrs) ? Kind::Object : Kind::Unknown;
          break;
        case Kind::Object:
          if (n == "mesh" || n == "components") {
            Object& o = part_.objects.back();
            if (o.has_mesh || o.has_components)
              return stop("object " + std::to_string(o.id) + " has more than one <mesh> or <components>");
            (n == "mesh" ? o.has_mesh : o.has_components) = true;
            k = n == "mesh" ? Kind::Mesh : Kind::Components;
          }
          break;
        case Kind::Mesh:
          if (n == "vertices") k = Kind::Vertices;
          else if (n == "triangles") k = Kind::Triangles;
          break;
        case Kind::Vertices:
          if (n == "vertex") {
            k = Kind::Vertex;
            Vec3d v;
            if (!number_attr(attrs, "x", "vertex", v.x) || !number_attr(attrs, "y", "vertex", v.y) ||
                !number_attr(attrs, "z", "vertex", v.z))
              return;
            if (++budget_.stored_verts > budget_.max_vertices())
              return stop("the package holds more than " + std::to_string(budget_.max_vertices()) +
                              " vertices, more than the limit of " + std::to_string(budget_.max_triangles) +
                              " triangles can use",
                          kLimitHint);
            part_.objects.back().vertices.push_back(v * unit_mm_);
          }
          break;
        case Kind::Triangles:
          if (n == "triangle") {
            k = Kind::Triangle;
            Object& o = part_.objects.back();
            std::array<uint64_t, 3> v{};
            if (!index_attr(attrs, "v1", "triangle", v[0]) || !index_attr(attrs, "v2", "triangle", v[1]) ||
                !index_attr(attrs, "v3", "triangle", v[2]))
              return;
            for (const uint64_t i : v)
              if (i >= o.vertices.size())
                return stop("triangle " + std::to_string(o.triangles.size()) + " of object " + std::to_string(o.id) +
                            " refers to vertex " + std::to_string(i) + " but the object has " +
                            std::to_string(o.vertices.size()) + " vertices");
            if (budget_.max_triangles && ++budget_.stored_tris > budget_.max_triangles)
              return stop("the package holds more than the limit of " + std::to_string(budget_.max_triangles) +
                              " triangles",
                          kLimitHint);
            o.triangles.push_back({uint32_t(v[0]), uint32_t(v[1]), uint32_t(v[2])});
          }
          break;
        case Kind::Components:
          if (n == "component") {
            k = Kind::Component;
            Ref r;
            if (!reference(attrs, "component", r)) return;
            part_.objects.back().components.push_back(std::move(r));
          }
          break;
        case Kind::Build:
          if (n == "item" && root_) {
            k = Kind::Item;
            Ref r;
            if (!reference(attrs, "item", r)) return;
            part_.items.push_back(std::move(r));
          }
          break;
        default:
          break;  // inside an element we skip (metadata, an extension's)
      }
    }
    stack_.push_back(k);
  }

  bool start_object(const XML_Char** attrs) {
    uint64_t id = 0;
    if (!index_attr(attrs, "id", "object", id)) return false;
    if (part_.by_id.count(id)) {
      stop("object id " + std::to_string(id) + " is defined twice");
      return false;
    }
    Object o;
    o.id = id;
    o.line = size_t(XML_GetCurrentLineNumber(parser_));
    if (const char* t = attr(attrs, "type")) {
      const std::string_view type = t;
      if (type != "model" && type != "solidsupport" && type != "support" && type != "surface" && type != "other") {
        stop("object " + std::to_string(id) + " has type=" + cut_quoted(type) +
             ", not one of model, solidsupport, support, surface, other");
        return false;
      }
      o.printable = type == "model" || type == "solidsupport";
    }
    part_.by_id.emplace(id, part_.objects.size());
    part_.objects.push_back(std::move(o));
    return true;
  }

  Part& part_;
  Budget& budget_;
  bool root_;
  XML_Parser parser_ = nullptr;
  std::vector<Kind> stack_;
  double unit_mm_ = 1.0;
  bool saw_model_ = false;
  std::optional<Pending> pending_;
};

/// Closes a libzip archive opened read-only.
struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};

/// One package: its zip, its parts, the limits; builds the merged mesh.
class Package {
 public:
  Package(const fs::path& file, const MeshReadOptions& opt) : file_(file) { budget_.max_triangles = opt.max_triangles; }

  [[noreturn]] void fail(const std::string& where, const std::string& what, const std::string& hint = k3mfHint) const {
    io_detail::fail(file_, where, what, hint);
  }

  /// Opens the zip (takes ownership of `src`, a libzip source).
  void open(zip_source_t* src) {
    zip_error_t err;
    zip_error_init(&err);
    zip_t* z = zip_open_from_source(src, ZIP_RDONLY, &err);
    if (!z) {
      zip_source_free(src);
      const std::string msg = zip_error_strerror(&err);
      zip_error_fini(&err);
      fail("", "cannot open it as a zip package (" + msg + ")");
    }
    zip_error_fini(&err);
    zip_.reset(z);
    const zip_int64_t n = zip_get_num_entries(z, 0);
    uint64_t model_bytes = 0;
    for (zip_int64_t i = 0; i < n; ++i) {
      zip_stat_t st;
      if (zip_stat_index(z, uint64_t(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME)) continue;
      const std::string key = part_key(st.name);
      entries_.emplace(key, uint64_t(i));
      if (ends_with(key, ".model") && (st.valid & ZIP_STAT_SIZE)) model_bytes = sat_add(model_bytes, st.size);
    }
    // The declared sizes, from the central directory: nothing is inflated yet.
    if (budget_.max_triangles && model_bytes > budget_.max_xml_bytes()) {
      fail("", "the package declares " + std::to_string(model_bytes / 1000000) + " MB of model data, room for more than the " +
                   "limit of " + std::to_string(budget_.max_triangles) + " triangles; not unpacked",
           kLimitHint);
    }
  }

  /// Streams entry `key` to `sink(data, n)`, `limit` bytes at most.
  template <class Sink>
  void inflate(const std::string& key, const std::string& name, uint64_t limit, const char* limit_what, Sink&& sink) {
    const uint64_t index = entries_.at(key);
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(zip_.get(), index, 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE))
      fail(name, "its size is unreadable in the zip directory");
    if (st.size > limit) fail(name, "it declares " + std::to_string(st.size) + " bytes, " + limit_what, kLimitHint);
    std::unique_ptr<zip_file_t, ZipFileCloser> f(zip_fopen_index(zip_.get(), index, 0));
    if (!f) fail(name, std::string("cannot unpack it (") + zip_strerror(zip_.get()) + ")");
    std::vector<char> buf(kChunk);
    uint64_t total = 0;
    for (;;) {
      const zip_int64_t got = zip_fread(f.get(), buf.data(), buf.size());
      if (got < 0) fail(name, std::string("cannot unpack it (") + zip_file_strerror(f.get()) + ")");
      if (got == 0) break;
      total += uint64_t(got);
      // A lying directory: count what is really inflated.
      if (total > st.size) fail(name, "it inflates to more than the " + std::to_string(st.size) + " bytes it declares");
      sink(buf.data(), size_t(got), false);
    }
    sink(buf.data(), 0, true);
  }

  /// The root model part: named by the 3dmodel relationship of _rels/.rels.
  std::string root_part() {
    if (entries_.count("_rels/.rels")) {
      std::string rels;
      inflate("_rels/.rels", "_rels/.rels", kMaxRelsBytes, "more than a relationships part needs",
              [&](const char* d, size_t n, bool) { rels.append(d, n); });
      if (auto target = model_target(rels)) {
        const std::string key = part_key(*target);
        if (!entries_.count(key))
          fail("_rels/.rels", "the model part it names, " + cut_quoted(*target) + ", is not in the package");
        return key;
      }
    }
    if (!entries_.count(std::string(kDefaultModelPart)))
      fail("", "the package has no 3D model part (_rels/.rels names none and 3D/3dmodel.model is missing)");
    return std::string(kDefaultModelPart);
  }

  /// Parses part `key` (once).
  Part& load_part(const std::string& key, bool root) {
    if (auto it = parts_.find(key); it != parts_.end()) return it->second;
    if (!zip_) fail("", "an object refers to the model part " + cut_quoted(key) + ", but only one model part was given");
    if (!entries_.count(key)) fail("", "an object refers to the model part " + cut_quoted(key) + ", which is not in the package");
    Part& part = parts_[key];
    part.name = key;
    ModelParser parser(part, budget_, root);
    const uint64_t left = budget_.max_xml_bytes() - std::min(budget_.max_xml_bytes(), budget_.xml_bytes);
    inflate(key, key, left, "more model data than the triangle limit allows", [&](const char* d, size_t n, bool final) {
      budget_.xml_bytes += n;
      parser.feed(file_, d, n, final);
    });
    return part;
  }

  /// Parses an XML model part given alone, as the root.
  void load_xml(std::string_view xml) {
    if (budget_.max_triangles && xml.size() > budget_.max_xml_bytes())
      fail("", "the model part holds " + std::to_string(xml.size() / 1000000) + " MB, more model data than the limit of " +
                   std::to_string(budget_.max_triangles) + " triangles allows",
           kLimitHint);
    root_ = "3d/3dmodel.model";
    Part& part = parts_[root_];
    part.name = root_;
    ModelParser parser(part, budget_, true);
    for (size_t off = 0;; off += kChunk) {  // in chunks, as from the zip
      const size_t n = std::min(kChunk, xml.size() - std::min(xml.size(), off));
      parser.feed(file_, xml.data() + std::min(off, xml.size()), n, n < kChunk);
      if (n < kChunk) break;
    }
  }

  void load_root() {
    root_ = root_part();
    load_part(root_, true);
  }

  TriangleMesh build() {
    Part& root = parts_.at(root_);
    uint64_t tris = 0, verts = 0, instances = 0;
    for (const Ref& item : root.items) {
      auto [part, obj] = resolve(root, item, "build item");
      expand(*part, *obj, 0);
      tris = sat_add(tris, obj->tris), verts = sat_add(verts, obj->verts), instances = sat_add(instances, obj->instances);
    }
    const size_t limit = budget_.max_triangles;
    if (limit && tris > limit) fail("build", too_many(tris, limit), kLimitHint);
    if (limit && verts > budget_.max_vertices())
      fail("build", "the build holds " + std::to_string(verts) + " vertices (components expanded), more than the limit of " +
                        std::to_string(limit) + " triangles can use",
           kLimitHint);
    if (limit && instances > limit)
      fail("build", "the components expand to " + std::to_string(instances) + " object instances, more than the limit of " +
                        std::to_string(limit) + " (triangles)",
           kLimitHint);
    TriangleMesh mesh;
    mesh.vertices.reserve(size_t(verts));
    mesh.faces.reserve(size_t(tris));
    for (const Ref& item : root.items) {
      auto [part, obj] = resolve(root, item, "build item");
      emit(*part, *obj, item.t, mesh);
    }
    return mesh;
  }

 private:
  /// The object a reference names, in the part it names.
  std::pair<Part*, Object*> resolve(Part& from, const Ref& r, const char* what) {
    Part* part = r.part.empty() ? &from : &load_part(r.part, false);
    const auto it = part->by_id.find(r.id);
    if (it == part->by_id.end())
      fail(from.name + " line " + std::to_string(r.line),
           std::string("a ") + what + " refers to object " + std::to_string(r.id) + ", which " + part->name +
               " does not define");
    return {part, &part->objects[it->second]};
  }

  /// Counts the triangles, vertices and instances `o` expands to (memoised;
  /// a cycle or nesting beyond kMaxComponentDepth is an error).
  void expand(Part& part, Object& o, int depth) {
    if (o.state == 2) return;
    const std::string where = part.name + " line " + std::to_string(o.line);
    if (o.state == 1) fail(where, "the components of object " + std::to_string(o.id) + " contain the object itself (a cycle)");
    if (depth > kMaxComponentDepth)
      fail(where, "components nest more than " + std::to_string(kMaxComponentDepth) + " levels deep");
    o.state = 1;
    o.instances = 1;
    if (o.has_mesh && o.printable) o.tris = o.triangles.size(), o.verts = o.vertices.size();
    for (const Ref& c : o.components) {
      auto [cp, child] = resolve(part, c, "component");
      expand(*cp, *child, depth + 1);
      o.tris = sat_add(o.tris, child->tris), o.verts = sat_add(o.verts, child->verts);
      o.instances = sat_add(o.instances, child->instances);
    }
    o.state = 2;
  }

  void emit(Part& part, const Object& o, const Affine& t, TriangleMesh& mesh) {
    if (o.has_mesh && o.printable) {
      const uint32_t base = uint32_t(mesh.vertices.size());
      for (const Vec3d& v : o.vertices) mesh.vertices.push_back(t.apply(v));
      for (const auto& f : o.triangles) mesh.faces.push_back({base + f[0], base + f[1], base + f[2]});
    }
    for (const Ref& c : o.components) {
      auto [cp, child] = resolve(part, c, "component");
      emit(*cp, *child, c.t.then_outer(t), mesh);
    }
  }

  /// The Target of the first relationship of the 3D model type in _rels/.rels.
  std::optional<std::string> model_target(const std::string& rels) {
    struct State {
      std::optional<std::string> target;
      bool doctype = false;
    } s;
    std::unique_ptr<XML_ParserStruct, void (*)(XML_Parser)> p(XML_ParserCreateNS(nullptr, kNsSep), XML_ParserFree);
    if (!p) throw std::bad_alloc();
    XML_SetUserData(p.get(), &s);
    XML_SetStartDoctypeDeclHandler(p.get(), [](void* u, const XML_Char*, const XML_Char*, const XML_Char*, int) {
      static_cast<State*>(u)->doctype = true;
    });
    XML_SetStartElementHandler(p.get(), [](void* u, const XML_Char* name, const XML_Char** attrs) {
      auto* st = static_cast<State*>(u);
      if (st->target || !ends_with(name, "Relationship")) return;
      const char *type = nullptr, *target = nullptr;
      for (const XML_Char** a = attrs; *a; a += 2) {
        if (std::strcmp(a[0], "Type") == 0) type = a[1];
        if (std::strcmp(a[0], "Target") == 0) target = a[1];
      }
      if (type && target && type == kModelRelType) st->target = target;
    });
    if (XML_Parse(p.get(), rels.data(), int(rels.size()), XML_TRUE) != XML_STATUS_OK)
      fail("_rels/.rels", std::string("the relationships XML is not well-formed: ") +
                              XML_ErrorString(XML_GetErrorCode(p.get())) + " (line " +
                              std::to_string(XML_GetCurrentLineNumber(p.get())) + ")");
    if (s.doctype) fail("_rels/.rels", "the relationships part has a DTD (<!DOCTYPE>), which OPC forbids");
    return s.target;
  }

  const fs::path& file_;
  Budget budget_;
  std::unique_ptr<zip_t, ZipCloser> zip_;
  std::unordered_map<std::string, uint64_t> entries_;  ///< part_key -> zip index
  std::map<std::string, Part> parts_;
  std::string root_;
};

TriangleMesh finish(Package& pkg) {
  TriangleMesh mesh = pkg.build();
  if (mesh.faces.empty()) {
    pkg.fail("", "the 3MF file has no mesh triangles in its build items (objects of type support, surface and other "
                 "are skipped)",
             "check that the model was exported with its geometry");
  }
  weld_vertices(mesh);
  return mesh;
}

}  // namespace

namespace io_detail {

TriangleMesh read_3mf_package(std::string_view zip_bytes, const fs::path& name, const MeshReadOptions& opt) {
  Package pkg(name, opt);
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(zip_bytes.data(), zip_bytes.size(), 0, &err);
  zip_error_fini(&err);
  if (!src) throw std::bad_alloc();
  pkg.open(src);
  pkg.load_root();
  return finish(pkg);
}

TriangleMesh read_3mf_model_xml(std::string_view xml, const fs::path& name, const MeshReadOptions& opt) {
  Package pkg(name, opt);
  pkg.load_xml(xml);
  return finish(pkg);
}

}  // namespace io_detail

TriangleMesh read_3mf(const fs::path& path, const MeshReadOptions& opt) {
  {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() + "': it does not exist or is not a file");
    }
  }
  Package pkg(path, opt);
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_file_create(path.c_str(), 0, -1, &err);
  if (!src) {
    const std::string msg = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw Error(ErrorKind::Io, "cannot open mesh file '" + path.string() + "': " + msg);
  }
  zip_error_fini(&err);
  pkg.open(src);
  pkg.load_root();
  return finish(pkg);
}

}  // namespace curvy
