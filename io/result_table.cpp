#include "io/result_table.hpp"

#include <cstdio>
#include <sstream>

namespace stribeck {

nlohmann::json summary_units() {
  return {{"length", "a (the smallest particle radius)"},
          {"force", "F_r (the DLVO repulsion scale)"},
          {"time", "1/γ0, γ0 = F_r/(6π η0 a²)"},
          {"shear_rate", "γ0 (γ̂ = γ̇/γ0)"},
          {"stress", "F_r/a² (σ/σ0 = 6π times the value)"},
          {"N1", "F_r/a²"},
          {"N2", "F_r/a²"},
          {"pressure", "F_r/a² (particle pressure)"},
          {"shear_stress", "F_r/a²"},
          {"eta_r", "1 (viscosity relative to the solvent's, η0)"},
          {"contact_number", "contacts per particle"},
          {"sliding_fraction", "1 (share of contacts at the Coulomb limit)"},
          {"overlap", "a (base-sphere overlap -h)"},
          {"seconds", "s (wall clock)"}};
}

namespace {
const nlohmann::json* average(const nlohmann::json& summary, const char* name) {
  const auto a = summary.find("averages");
  if (a == summary.end()) return nullptr;
  const auto it = a->find(name);
  return it == a->end() ? nullptr : &*it;
}

std::string mean_error(const nlohmann::json* m, const char* unit = "") {
  if (!m || !m->contains("mean")) return "-";
  char text[160];
  const double mean = (*m)["mean"].is_number() ? (*m)["mean"].get<double>() : 0.0;
  const double error = (*m)["error"].is_number() ? (*m)["error"].get<double>() : 0.0;
  const bool converged = m->value("error_converged", false);
  std::snprintf(text, sizeof text, "%.4g ± %.2g%s%s", mean, error, unit, converged ? "" : "  (error not converged)");
  return text;
}

std::string number(const nlohmann::json& summary, const char* key, const char* format) {
  const auto it = summary.find(key);
  if (it == summary.end() || !it->is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, it->get<double>());
  return text;
}
}  // namespace

std::string result_table(const nlohmann::json& summary) {
  std::ostringstream out;
  auto row = [&](const char* name, const std::string& value) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-18s %s\n", name, value.c_str());
    out << line;
  };
  const std::string status = summary.value("status", "unknown");
  row("status", status + (summary.value("resumed_from_checkpoint", false) ? " (resumed from checkpoint)" : ""));
  row("strain", number(summary, "strain", "%.4g") + " (averages from " + number(summary, "steady_from", "%.3g") + ")");
  row("steps", number(summary, "steps", "%.0f"));
  if (summary.contains("stress_control")) {
    const nlohmann::json& s = summary["stress_control"];
    char text[160];
    std::snprintf(text, sizeof text, "%.4g ± %.2g  (stress control, mean rate %.4g)", s.value("eta_r", 0.0),
                  s.value("eta_r_error", 0.0), s.value("mean_shear_rate", 0.0));
    row("eta_r", text);
  } else {
    row("eta_r", mean_error(average(summary, "eta_r/total")));
  }
  row("  hydrodynamic", mean_error(average(summary, "eta_r/hydrodynamic")));
  row("  contact", mean_error(average(summary, "eta_r/contact")));
  row("  non-contact", mean_error(average(summary, "eta_r/noncontact")));
  row("N1", mean_error(average(summary, "N1"), " F_r/a²"));
  row("N2", mean_error(average(summary, "N2"), " F_r/a²"));
  row("pressure", mean_error(average(summary, "pressure"), " F_r/a²"));
  row("contact number", mean_error(average(summary, "microstructure/contact_number"), " per particle"));
  row("sliding fraction", mean_error(average(summary, "microstructure/sliding_fraction")));
  const auto seconds = summary.find("seconds");
  std::string wall = "-";
  if (seconds != summary.end() && seconds->contains("wall")) {
    char text[64];
    std::snprintf(text, sizeof text, "%.1f s", (*seconds)["wall"].get<double>());
    wall = text;
  }
  row("wall time", wall);
  // Only an MPI run says how its ranks shared the work (docs/model.md §7.3.2).
  if (summary.contains("assembly") && summary["assembly"].is_string() && summary["assembly"] != "serial")
    row("ranks", summary["assembly"].get<std::string>());
  row("steps per strain", number(summary, "steps_per_unit_strain", "%.0f"));
  // The averaging window's own cost, the figure to compare between codes (docs/compatibility.md).
  const auto window = summary.find("steady_window");
  if (window != summary.end() && window->is_object() && (*window)["per_unit_strain"]["steps"].is_number()) {
    const nlohmann::json& per = (*window)["per_unit_strain"];
    char wall_text[32] = "-", text[200];
    if (per["wall_seconds"].is_number()) std::snprintf(wall_text, sizeof wall_text, "%.3g", per["wall_seconds"].get<double>());
    std::snprintf(text, sizeof text, "%.0f steps, %s s, %.0f factorizations per strain (strain %.3g-%.3g)",
                  per["steps"].get<double>(), wall_text, per["factorizations"].get<double>(),
                  (*window)["from_strain"].get<double>(), (*window)["to_strain"].get<double>());
    row("averaging window", text);
  }
  return out.str();
}

}  // namespace stribeck
