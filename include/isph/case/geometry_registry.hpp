#pragma once
// The geometries a case may choose with case.geometry: each one its section of the schema
// and its builder, in a file of its own under src/case/geometries/, listed once in
// src/case/geometries/registry.cpp. A new geometry is a new file there and its line in
// that list; nothing else chooses between geometries.
#include <functional>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/io/setting.hpp"

namespace isph {

/// What a geometry's builder works on: the resolved case, and the setup it completes
/// (scheme settings already filled; it adds the scene, the end time, the turning law,
/// periodicity, ...).
struct GeometryBuild {
  const io::Parameters& params;
  CaseSetup& setup;

  /// "FILE:LINE: key 'KEY'" (or the case's name where KEY has its default), for messages.
  [[nodiscard]] std::string where(const std::string& key) const;
  /// Refuses a spacing that would put more particles in `area` [m^2] than memory holds.
  void check_count(Real area, const char* what) const;
};

struct Geometry {
  std::string name;     ///< the value of case.geometry
  std::string summary;  ///< a phrase for the documentation of case.geometry
  /// Adds the geometry's settings to the schema, each applying when case.geometry = name.
  std::function<void(io::Schema&)> declare;
  std::function<void(GeometryBuild&)> build;
};

/// A geometry from its settings (Params holds them; its default-constructed values are the
/// defaults) and a builder that gets them filled from the case.
template <class Params>
Geometry make_geometry(std::string name, std::string summary, io::Settings<Params> settings,
                       void (*build)(const Params&, GeometryBuild&)) {
  settings.applying_when("case.geometry=" + name);
  Geometry g;
  g.name = std::move(name);
  g.summary = std::move(summary);
  g.declare = [settings](io::Schema& schema) { settings.declare(schema, Params{}); };
  g.build = [settings, build](GeometryBuild& b) {
    Params p;
    settings.fill(p, b.params);
    build(p, b);
  };
  return g;
}

/// Every geometry, in the order case.geometry lists them.
const std::vector<Geometry>& geometries();

}  // namespace isph
