#include "sim/provenance.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <stdexcept>

#include "sim/build_info.hpp"
#include "sim/plugins.hpp"

namespace wmsim {

namespace {

class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256: cannot start");
  }
  void add(const void* data, std::size_t n) {
    if (EVP_DigestUpdate(ctx_.get(), data, n) != 1) throw std::runtime_error("SHA-256: cannot hash");
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &n) != 1) throw std::runtime_error("SHA-256: cannot finish");
    static constexpr char kHex[] = "0123456789abcdef";
    std::string s;
    s.reserve(2 * n);
    for (unsigned int i = 0; i < n; ++i) {
      s += kHex[md[i] >> 4];
      s += kHex[md[i] & 15];
    }
    return s;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

}  // namespace

std::string sha256_hex(std::string_view bytes) {
  Sha256 h;
  h.add(bytes.data(), bytes.size());
  return h.hex();
}

std::string sha256_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read to hash it");
  Sha256 h;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    if (in.gcount() > 0) h.add(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(path + ": read error while hashing it");
  return h.hex();
}

namespace {
// A file's SHA-256 now, "" when it is gone or unreadable.
std::string hash_now(const std::string& path) {
  try {
    return sha256_file(path);
  } catch (const std::exception&) {
    return "";
  }
}
}  // namespace

RunIdentity code_identity(const Scenario& scenario) {
  RunIdentity id;
  id.version = std::string(build_info().version);
  id.build_id = std::string(build_info().build_id);
  for (const PluginUse& u : plugins_used(scenario)) {
    if (const PluginIdentity* p = loaded_plugin_identity(u.plugin)) {
      PluginIdentity q = *p;
      q.role = u.role;
      q.name = u.name;
      id.plugins.push_back(std::move(q));
    }
  }
  if (scenario.network.model == NetworkModel::trace) {
    // An unreadable trace hashes as nothing here: the run that reads it says what is wrong.
    id.inputs.push_back({"network_trace", scenario.network.trace.file, hash_now(scenario.network.trace.file)});
  }
  return id;
}

RunIdentity run_identity(const Scenario& scenario, std::string_view scenario_yaml) {
  RunIdentity id = code_identity(scenario);
  id.scenario_sha256 = sha256_hex(scenario_yaml);
  return id;
}

std::string stale_code(const std::optional<RunIdentity>& stored, std::map<std::string, std::string>& hashes) {
  RunIdentity now;
  now.version = std::string(build_info().version);
  now.build_id = std::string(build_info().build_id);
  if (!stored) return code_difference(stored, now);
  const auto cached = [&](const std::string& path) -> const std::string& {
    auto it = hashes.find(path);
    if (it == hashes.end()) it = hashes.emplace(path, hash_now(path)).first;
    return it->second;
  };
  for (const PluginIdentity& p : stored->plugins) {
    const std::string& h = cached(p.path);
    if (h.empty()) return "made with plugin " + p.path + " (" + p.name + "), which is gone";
    PluginIdentity q = p;
    q.sha256 = h;
    now.plugins.push_back(std::move(q));
  }
  for (const InputIdentity& in : stored->inputs) {
    const std::string& h = cached(in.path);
    if (h.empty()) return "made with " + in.role + " " + in.path + ", which is gone";
    InputIdentity q = in;
    q.sha256 = h;
    now.inputs.push_back(std::move(q));
  }
  return code_difference(stored, now);
}

std::string version_text() {
  const BuildInfo& b = build_info();
  std::string s = "wmsim " + std::string(b.version) + " (build " + std::string(b.build_id.substr(0, 12));
  if (!b.git_commit.empty()) s += ", commit " + std::string(b.git_commit);
  s += ", " + std::string(b.build_type.empty() ? "no build type" : b.build_type) + ", " + std::string(b.compiler) + ")";
  return s;
}

}  // namespace wmsim
