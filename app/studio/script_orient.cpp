// Script actions of the stable poses: list them (as the Optimise button does),
// pick one, place on a face. The list is written once the job has finished.
#include <nlohmann/json.hpp>

#include "app.hpp"
#include "curvy/core/atomic_file.hpp"
#include "curvy/core/error.hpp"
#include "curvy/pipeline/orient_report.hpp"
#include "script.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace curvy::studio {

namespace {
json choice_json(const Document::OrientChoice& c, size_t rank) {
  json j(orient_candidate_json(c.candidate, rank));
  j["rotate_deg"] = c.rotate_deg;
  j["thumbnail"] = {c.thumbnail.width, c.thumbnail.height};
  return j;
}

/// Relative to the script's folder, as every other action's paths.
fs::path out_path(const json& a, const fs::path& base) {
  if (!a.is_string() || a.get<std::string>().empty())
    throw Error(ErrorKind::BadInput, "orient_candidates.out takes a file path (a non-empty string)");
  const fs::path p = a.get<std::string>();
  return p.is_relative() ? base / p : p;
}

Vec3d point_of(const json& a, const char* name) {
  const json p = a.is_object() ? a.value("point", json()) : json();
  if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
    throw Error(ErrorKind::BadInput, std::string(name) + " takes {\"point\": [x, y, z]} (a point on the face)");
  return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
}
}  // namespace

bool ScriptRunner::start_orient_action(App& app, const std::string& name, const json& arg, const fs::path& base) {
  if (name == "orient_candidates") {
    // {"n": N, "out": PATH.json, "apply": true}: the list the Optimise button shows.
    if (!arg.is_object()) throw Error(ErrorKind::BadInput, "orient_candidates takes {\"n\": N, \"out\": PATH.json}");
    const int n = arg.value("n", 4);
    if (n < 1) throw Error(ErrorKind::BadInput, "orient_candidates: n is at least 1");
    app.orient_candidates(size_t(n), arg.value("apply", true));
    wait_ = Wait::Job;
    if (arg.contains("out")) {
      const fs::path out = out_path(arg["out"], base);
      after_job_ = [&app, out] {
        json list = json::array();
        const auto& cs = app.document().orient_candidates();
        for (size_t i = 0; i < cs.size(); ++i) list.push_back(choice_json(cs[i], i + 1));
        write_file_atomically(out, [&](std::ostream& o) { o << list.dump(2) << "\n"; });
      };
    }
  } else if (name == "pick_candidate") {
    if (!arg.is_number_integer() || arg.get<int>() < 1)
      throw Error(ErrorKind::BadInput, "pick_candidate takes a rank (1 = the best pose listed)");
    app.pick_candidate(size_t(arg.get<int>()));
  } else if (name == "place_on_face") {
    app.place_on_face_at(point_of(arg, "place_on_face"));
  } else {
    return false;
  }
  return true;
}

}  // namespace curvy::studio
