#include "eval/provenance.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "base/errors.hpp"
#include "base/files.hpp"
#include "model/run_layout.hpp"

namespace wmsim {

namespace fs = std::filesystem;

namespace {

std::string short_hash(const std::string& h) { return h.substr(0, 12); }

std::string plugin_label(const PluginIdentity& p) { return fs::path(p.path).filename().string() + " (" + p.name + ")"; }

}  // namespace

std::string RunIdentity::code_label() const {
  std::string s = "wmsim " + (version.empty() ? std::string("?") : version) + " build " +
                  (build_id.empty() ? std::string("unknown") : short_hash(build_id));
  for (const PluginIdentity& p : plugins) {
    const std::string file = fs::path(p.path).filename().string();
    s += p.role == "opponent_tracker" ? "; opponent tracker " + p.name + " of plugin " + file : "; plugin " + file;
    s += " sha256 " + short_hash(p.sha256);
  }
  for (const InputIdentity& in : inputs)
    s += "; " + in.role + " " + fs::path(in.path).filename().string() + " sha256 " + short_hash(in.sha256);
  return s;
}

std::string provenance_yaml(const RunIdentity& id) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "wmsim" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << id.version;
  out << YAML::Key << "build_id" << YAML::Value << id.build_id;
  out << YAML::EndMap;
  out << YAML::Key << "plugins" << YAML::Value;
  if (id.plugins.empty()) {
    out << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
  } else {
    out << YAML::BeginSeq;
    for (const PluginIdentity& p : id.plugins) {
      out << YAML::BeginMap;
      out << YAML::Key << "role" << YAML::Value << p.role;
      out << YAML::Key << "name" << YAML::Value << p.name;
      out << YAML::Key << "path" << YAML::Value << p.path;
      out << YAML::Key << "sha256" << YAML::Value << p.sha256;
      out << YAML::Key << "interface_version" << YAML::Value << p.interface_version;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!id.inputs.empty()) {
    out << YAML::Key << "inputs" << YAML::Value << YAML::BeginSeq;
    for (const InputIdentity& in : id.inputs) {
      out << YAML::BeginMap;
      out << YAML::Key << "role" << YAML::Value << in.role;
      out << YAML::Key << "path" << YAML::Value << in.path;
      out << YAML::Key << "sha256" << YAML::Value << in.sha256;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::Key << "scenario_sha256" << YAML::Value << id.scenario_sha256;
  out << YAML::EndMap;
  return "# The code that made this run (README \"What a folder guarantees\").\n" + std::string(out.c_str()) + "\n";
}

std::optional<RunIdentity> read_provenance(const std::string& run_dir) {
  const fs::path path = fs::path(run_dir) / run_layout::kProvenance;
  if (!fs::exists(path)) return std::nullopt;
  const std::string text = read_file_bounded(path.string(), 1u << 20, "provenance file");
  const auto where = [&](const YAML::Node& n, const std::string& key) {
    const YAML::Mark m = n.Mark();
    return path.string() +
           (m.is_null() ? std::string() : ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1)) +
           ": " + key;
  };
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw InputError(path.string() + ": not a provenance file (expected a mapping)");
    const auto text_of = [&](const YAML::Node& parent, const char* key, const std::string& at) {
      const YAML::Node n = parent[key];
      if (!n || !n.IsScalar()) throw InputError(where(parent, at + key) + ": missing or not a value");
      return n.as<std::string>();
    };
    RunIdentity id;
    const YAML::Node w = root["wmsim"];
    if (!w || !w.IsMap()) throw InputError(where(root, "wmsim") + ": missing or not a mapping");
    id.version = text_of(w, "version", "wmsim.");
    id.build_id = text_of(w, "build_id", "wmsim.");
    const YAML::Node plugins = root["plugins"];
    if (plugins && !plugins.IsSequence()) throw InputError(where(plugins, "plugins") + ": not a list");
    if (plugins) {
      for (std::size_t i = 0; i < plugins.size(); ++i) {
        const YAML::Node p = plugins[i];
        const std::string at = "plugins." + std::to_string(i) + ".";
        if (!p.IsMap()) throw InputError(where(p, at.substr(0, at.size() - 1)) + ": not a mapping");
        PluginIdentity pi;
        pi.role = text_of(p, "role", at);
        pi.name = text_of(p, "name", at);
        pi.path = text_of(p, "path", at);
        pi.sha256 = text_of(p, "sha256", at);
        try {
          pi.interface_version = p["interface_version"].as<int>();
        } catch (const YAML::Exception&) {
          throw InputError(where(p, at + "interface_version") + ": missing or not a whole number");
        }
        id.plugins.push_back(std::move(pi));
      }
    }
    const YAML::Node inputs = root["inputs"];
    if (inputs && !inputs.IsSequence()) throw InputError(where(inputs, "inputs") + ": not a list");
    if (inputs) {
      for (std::size_t i = 0; i < inputs.size(); ++i) {
        const YAML::Node n = inputs[i];
        const std::string at = "inputs." + std::to_string(i) + ".";
        if (!n.IsMap()) throw InputError(where(n, at.substr(0, at.size() - 1)) + ": not a mapping");
        id.inputs.push_back({text_of(n, "role", at), text_of(n, "path", at), text_of(n, "sha256", at)});
      }
    }
    id.scenario_sha256 = text_of(root, "scenario_sha256", "");
    return id;
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg);
  }
}

std::string code_difference(const std::optional<RunIdentity>& stored, const RunIdentity& now) {
  if (!stored) return "made before its code was recorded (no " + std::string(run_layout::kProvenance) + ")";
  if (stored->version != now.version || stored->build_id != now.build_id) {
    return "made by another build (wmsim " + stored->version + " build " + short_hash(stored->build_id) + ", now " +
           now.version + " build " + short_hash(now.build_id) + ")";
  }
  for (const PluginIdentity& p : now.plugins) {
    const PluginIdentity* was = nullptr;
    for (const PluginIdentity& q : stored->plugins)
      if (q.role == p.role && q.name == p.name) was = &q;
    if (!was) return "made without plugin " + plugin_label(p);
    if (was->sha256 != p.sha256) {
      return "made with another plugin " + plugin_label(p) + " (sha256 " + short_hash(was->sha256) + ", now " +
             short_hash(p.sha256) + ")";
    }
    if (was->interface_version != p.interface_version) {
      return "made with plugin " + plugin_label(p) + " at interface version " + std::to_string(was->interface_version) +
             ", now " + std::to_string(p.interface_version);
    }
  }
  for (const PluginIdentity& q : stored->plugins) {
    bool kept = false;
    for (const PluginIdentity& p : now.plugins) kept |= q.role == p.role && q.name == p.name;
    if (!kept) return "made with plugin " + plugin_label(q) + ", which it does not use now";
  }
  for (const InputIdentity& in : now.inputs) {
    const InputIdentity* was = nullptr;
    for (const InputIdentity& q : stored->inputs)
      if (q.role == in.role && q.path == in.path) was = &q;
    if (!was) return "made without " + in.role + " " + in.path;
    if (was->sha256 != in.sha256) {
      return "made with another " + in.role + " " + in.path + " (sha256 " + short_hash(was->sha256) + ", now " +
             short_hash(in.sha256) + ")";
    }
  }
  for (const InputIdentity& q : stored->inputs) {
    bool kept = false;
    for (const InputIdentity& in : now.inputs) kept |= q.role == in.role && q.path == in.path;
    if (!kept) return "made with " + q.role + " " + q.path + ", which it does not read now";
  }
  return "";
}

}  // namespace wmsim
