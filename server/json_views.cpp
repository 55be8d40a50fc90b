#include "server/json_views.hpp"

#include "jobs/slurm_executor.hpp"
#include "server/problem.hpp"

namespace ballast::server {

using nlohmann::json;

namespace {
// Errors may quote what a run read (a file's bytes); the rest of a row came from parsed, valid JSON.
json text_or_null(const std::string& text) { return text.empty() ? json(nullptr) : json(valid_utf8(text)); }
json number_or_null(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

json running_json(const jobs::RunningRun& r) {
  json out = {{"run_id", r.run_id}, {"phase", r.progress.phase}, {"simulated_time", r.progress.simulated_time},
              {"fraction", r.progress.fraction}};
  if (r.slurm) {
    out["slurm"] = {{"task", r.slurm->task}, {"state", r.slurm->state}, {"node", r.slurm->node},
                    {"reason", r.slurm->reason}};
  }
  return out;
}

json slurm_task_or_null(const std::string& task) {
  return task.empty() || jobs::is_batch_marker(task) ? json(nullptr) : json(task);
}
}  // namespace

std::string job_path(std::int64_t id) { return "/api/v1/jobs/" + std::to_string(id); }
std::string run_path(std::int64_t id) { return "/api/v1/runs/" + std::to_string(id); }

json job_json(const jobs::JobRow& job, const std::vector<jobs::RunRow>& runs,
              const std::vector<jobs::RunningRun>& running, bool detailed) {
  std::int64_t done = 0, failed = 0, succeeded = 0;
  for (const jobs::RunRow& r : runs) {
    if (r.state == jobs::RunState::Succeeded) ++succeeded;
    if (r.state == jobs::RunState::Failed) ++failed;
    if (r.state != jobs::RunState::Queued && r.state != jobs::RunState::Running) ++done;
  }
  json running_list = json::array();
  double partial = 0.0;
  for (const jobs::RunningRun& r : running) {
    running_list.push_back(running_json(r));
    partial += r.progress.fraction;
  }
  const std::int64_t total = std::max<std::int64_t>(job.planned_runs, static_cast<std::int64_t>(runs.size()));
  json out = {{"id", job.id},
              {"url", job_path(job.id)},
              {"kind", jobs::kind_name(job.kind)},
              {"name", job.name},
              {"priority", job.priority},
              {"state", jobs::state_name(job.state)},
              {"stage", job.stage},
              {"progress",
               {{"runs_done", done},
                {"runs_succeeded", succeeded},
                {"runs_failed", failed},
                {"runs_total", total},
                {"running", running_list},
                {"fraction", total > 0 ? (static_cast<double>(done) + partial) / static_cast<double>(total) : 0.0}}},
              {"created_at", job.created_at},
              {"started_at", text_or_null(job.started_at)},
              {"finished_at", text_or_null(job.finished_at)},
              {"error", text_or_null(job.error)},
              {"result", job.result.empty() ? json(nullptr) : json::parse(job.result)},
              {"engine_version", job.engine_version},
              {"links",
               {{"runs", job_path(job.id) + "/runs"},
                {"surface", job.kind == jobs::JobKind::Calibration ? json(job_path(job.id) + "/surface") : json(nullptr)},
                {"cancel", job_path(job.id) + "/cancel"}}}};
  if (detailed) out["request"] = json::parse(job.request);
  return out;
}

json run_summary_json(const jobs::RunRow& r) {
  return {{"id", r.id},
          {"url", run_path(r.id)},
          {"job_id", r.job_id},
          {"stage", r.stage},
          {"index", r.index},
          {"state", jobs::state_name(r.state)},
          {"parameters", json::parse(r.parameters)},
          {"seed", r.seed},
          {"heap", r.heap},
          {"heap_reason", r.heap || r.heap_reason.empty() ? json(nullptr) : json(r.heap_reason)},
          {"angle_of_repose_deg", number_or_null(r.angle_deg)},
          {"slope_fit_angle_deg", number_or_null(r.slope_fit_angle_deg)},
          {"wall_time", number_or_null(r.wall_time)},
          {"attempts", r.attempts},
          {"slurm_task", slurm_task_or_null(r.executor_task)},
          {"task_failures", r.task_failures},
          {"started_at", text_or_null(r.started_at)},
          {"finished_at", text_or_null(r.finished_at)},
          {"error", text_or_null(r.error)}};
}

json run_json(const jobs::RunRow& r, const std::string& result, const std::vector<jobs::RunningRun>& running) {
  json out = run_summary_json(r);
  out["input"] = json::parse(r.input);
  out["point"] = json::parse(r.point);
  out["engine_version"] = text_or_null(r.engine_version);
  out["result"] = result.empty() ? json(nullptr) : json::parse(result);
  out["progress"] = nullptr;
  for (const jobs::RunningRun& p : running) {
    if (p.run_id == r.id) out["progress"] = running_json(p);
  }
  return out;
}

}  // namespace ballast::server
