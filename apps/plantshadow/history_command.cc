// `plantshadow history list|show ID|diff ID1 ID2 [--db FILE | --plant FILE]`:
// the captures kept by `watch` (history/history_db.h). The database defaults to
// the one next to the plant file (<folder>/<stem>.history.sqlite).
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "command.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/history/change_detection.h"
#include "plantshadow/history/history_db.h"

namespace plantshadow::cli {
namespace {

struct HistoryArgs {
  std::string db;
  std::string plant;
  bool json = false;
  std::int64_t id = 0;
  std::int64_t id2 = 0;
  std::string part = "summary";
  std::string out;
  double min_move_mm = 50.0;
  double min_turn_deg = 1.0;
};

Result<HistoryDb> OpenFor(const HistoryArgs& a) {
  if (a.db.empty() && a.plant.empty())
    return MakeError(ErrorCode::kInvalidArgument, "history: give --db FILE or --plant FILE (the database next to it)");
  const std::filesystem::path path = a.db.empty() ? HistoryDb::DefaultPathFor(a.plant) : std::filesystem::path(a.db);
  return HistoryDb::Open(path, HistoryDb::Mode::kReadOnly);
}

void AddDbOptions(CLI::App& sub, HistoryArgs& a) {
  sub.add_option("--db", a.db, "History database (SQLite)");
  sub.add_option("--plant", a.plant, "Plant file; the database is <folder>/<stem>.history.sqlite");
}

int List(const HistoryArgs& a) {
  auto db = OpenFor(a);
  if (!db.ok()) return Fail(db.error().message);
  auto list = db->ListCaptures();
  if (!list.ok()) return Fail(list.error().message);
  if (a.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : *list)
      j.push_back({{"id", r.id}, {"captured_at", r.captured_at}, {"kind", r.kind}, {"plant", r.plant_name},
                   {"plant_version", r.plant_version}, {"camera_seconds", r.camera_seconds},
                   {"facilities_found", r.facilities_found}, {"facilities_total", r.facilities_total},
                   {"changed", r.changed}});
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%6s  %-20s  %-12s  %-16s  %7s  %9s  %s\n", "id", "captured at", "kind", "plant (version)", "found",
              "camera s", "changed");
  for (const auto& r : *list) {
    const std::string plant = r.plant_name + " (v" + std::to_string(r.plant_version) + ")";
    std::printf("%6lld  %-20s  %-12s  %-16s  %3d/%-3d  %9.1f  %s\n", static_cast<long long>(r.id), r.captured_at.c_str(),
                r.kind.c_str(), plant.c_str(), r.facilities_found, r.facilities_total, r.camera_seconds,
                r.changed ? "yes" : "");
  }
  std::printf("%zu capture(s) in %s\n", list->size(), db->path().c_str());
  return 0;
}

int Show(const HistoryArgs& a) {
  auto db = OpenFor(a);
  if (!db.ok()) return Fail(db.error().message);
  auto c = db->GetCapture(a.id);
  if (!c.ok()) return Fail(c.error().message);
  if (a.part == "layout") return std::cout << c->layout_json, 0;
  if (a.part == "report") return std::cout << c->report_json, 0;
  if (a.part == "observations") return std::cout << c->observations_json, 0;
  if (a.part == "plant") return std::cout << c->plant_yaml, 0;
  if (a.part == "changes") {
    if (c->changes_json.empty()) return Fail("capture " + std::to_string(a.id) + " has no capture before it to compare with");
    return std::cout << c->changes_json, 0;
  }
  const CaptureRecord& r = c->record;
  std::printf("capture %lld: %s, %s\n  plant %s version %d (sha256 %s)\n  camera %s, %.1f s camera time\n"
              "  facilities found %d of %d; changed: %s\n  exports in %s:\n",
              static_cast<long long>(r.id), r.captured_at.c_str(), r.kind.c_str(), r.plant_name.c_str(), r.plant_version,
              r.plant_digest.c_str(), r.camera.c_str(), r.camera_seconds, r.facilities_found, r.facilities_total,
              r.changed ? "yes" : "no", r.export_dir.empty() ? "(none)" : r.export_dir.c_str());
  for (const auto& e : c->exports)
    std::printf("    %-40s %10lld bytes  %s\n", e.name.c_str(), static_cast<long long>(e.bytes), e.sha256.c_str());
  auto shadow = ShadowFromJson(c->layout_json, db->path().string() + " capture " + std::to_string(a.id));
  if (!shadow.ok()) return Fail(shadow.error().message);
  std::printf("  %-14s %9s %9s %9s %8s\n", "facility", "x m", "y m", "yaw deg", "σ mm");
  for (const auto& f : shadow->facilities) {
    if (!f.found) {
      std::printf("  %-14s not found\n", f.id.c_str());
      continue;
    }
    std::printf("  %-14s %9.3f %9.3f %9.2f %8.1f\n", f.id.c_str(), f.plant_from_facility.position.x(),
                f.plant_from_facility.position.y(), f.plant_from_facility.yaw * 180.0 / 3.141592653589793,
                1e3 * std::max(f.SigmaX(), f.SigmaY()));
  }
  return 0;
}

int Diff(const HistoryArgs& a) {
  auto db = OpenFor(a);
  if (!db.ok()) return Fail(db.error().message);
  auto c1 = db->GetCapture(a.id);
  if (!c1.ok()) return Fail(c1.error().message);
  auto c2 = db->GetCapture(a.id2);
  if (!c2.ok()) return Fail(c2.error().message);
  auto s1 = ShadowFromJson(c1->layout_json, db->path().string() + " capture " + std::to_string(a.id));
  if (!s1.ok()) return Fail(s1.error().message);
  auto s2 = ShadowFromJson(c2->layout_json, db->path().string() + " capture " + std::to_string(a.id2));
  if (!s2.ok()) return Fail(s2.error().message);
  ChangeOptions options;
  options.min_translation = a.min_move_mm / 1000.0;
  options.min_rotation = a.min_turn_deg * 3.141592653589793 / 180.0;
  auto report = DetectChanges(*s1, *s2, options);
  if (!report.ok()) return Fail(report.error().message);
  report->before_capture = a.id;
  report->after_capture = a.id2;
  const std::string json = ChangeReportToJson(*report);
  if (!a.out.empty()) {
    const Status s = WriteFileAtomically(a.out, json);
    if (!s.ok()) return Fail(s.error().message);
  }
  if (a.json) std::cout << json;
  else std::cout << ChangeReportTable(*report);
  return 0;
}

RunFn SetupHistory(CLI::App& sub) {
  auto args = std::make_shared<HistoryArgs>();
  sub.require_subcommand(1);
  CLI::App* list = sub.add_subcommand("list", "The captures, newest first");
  AddDbOptions(*list, *args);
  list->add_flag("--json", args->json, "As JSON");
  CLI::App* show = sub.add_subcommand("show", "One capture: its record, exports and facilities (or one stored file)");
  show->add_option("ID", args->id, "Capture id")->required();
  AddDbOptions(*show, *args);
  show->add_option("--part", args->part, "summary (default), layout, report, observations, changes, plant")
      ->check(CLI::IsMember({"summary", "layout", "report", "observations", "changes", "plant"}));
  CLI::App* diff = sub.add_subcommand("diff", "What changed between two captures (changes.json / a table)");
  diff->add_option("ID1", args->id, "Earlier capture id")->required();
  diff->add_option("ID2", args->id2, "Later capture id")->required();
  AddDbOptions(*diff, *args);
  diff->add_flag("--json", args->json, "Print changes.json instead of the table");
  diff->add_option("--out", args->out, "Also write changes.json to this file");
  diff->add_option("--min-move-mm", args->min_move_mm, "Smallest move that counts (default 50 mm)");
  diff->add_option("--min-turn-deg", args->min_turn_deg, "Smallest rotation that counts (default 1 deg)");
  return [args, list, show, diff] {
    if (list->parsed()) return List(*args);
    if (show->parsed()) return Show(*args);
    if (diff->parsed()) return Diff(*args);
    return Fail("history: expected list, show or diff");
  };
}

}  // namespace

PLANTSHADOW_COMMAND(history, "history", "The stored captures: list, show ID, diff ID1 ID2", SetupHistory);

}  // namespace plantshadow::cli
