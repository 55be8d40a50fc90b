#include "jobs/store.hpp"

#include <array>

#include "jobs/errors.hpp"

namespace ballast::jobs {

namespace {

// Migration i takes a file from version i to i + 1. Append, never edit: files in the field went through the
// old ones.
const std::array<const char*, 3> kMigrations = {
    // 0 -> 1: the tables.
    R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL, name TEXT NOT NULL, priority INTEGER NOT NULL,
  state TEXT NOT NULL, stage TEXT NOT NULL,
  request TEXT NOT NULL,                       -- the full request, every default filled in
  planned_runs INTEGER NOT NULL,
  created_at TEXT NOT NULL, started_at TEXT, finished_at TEXT,
  error TEXT, result TEXT, engine_version TEXT NOT NULL);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  stage TEXT NOT NULL, idx INTEGER NOT NULL,
  state TEXT NOT NULL,
  parameters TEXT NOT NULL, seed INTEGER NOT NULL,
  input TEXT NOT NULL,                         -- the full repose config of the run
  point TEXT NOT NULL,
  engine_version TEXT, started_at TEXT, finished_at TEXT, error TEXT,
  wall_time REAL, angle_deg REAL, slope_fit_angle_deg REAL, heap INTEGER NOT NULL DEFAULT 0,
  attempts INTEGER NOT NULL DEFAULT 0,
  result TEXT,                                 -- result.json without the particles
  UNIQUE (job_id, stage, idx));
CREATE TABLE measurements (                    -- per run and measuring direction
  run_id INTEGER NOT NULL REFERENCES runs(id),
  direction INTEGER NOT NULL,
  base_radius REAL NOT NULL, direction_angle_deg REAL, slope_fit_angle_deg REAL, apex_height REAL NOT NULL,
  PRIMARY KEY (run_id, direction));
CREATE TABLE surfaces (
  job_id INTEGER PRIMARY KEY REFERENCES jobs(id),
  response TEXT NOT NULL, terms TEXT NOT NULL, coefficients TEXT NOT NULL, anova TEXT NOT NULL,
  statistics TEXT NOT NULL, selection TEXT NOT NULL, optimum TEXT NOT NULL, grid TEXT NOT NULL,
  data TEXT NOT NULL,                          -- the runs the fit used: settings, seed, angle
  created_at TEXT NOT NULL, engine_version TEXT NOT NULL);
CREATE TABLE lab_sets (
  id INTEGER PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES jobs(id),
  data TEXT NOT NULL, n INTEGER NOT NULL, mean_deg REAL NOT NULL, sd_deg REAL NOT NULL, se_deg REAL NOT NULL,
  created_at TEXT NOT NULL);
)sql",
    // 1 -> 2: the queue's claim looks runs up by state; without the index each claim scans every run ever made.
    R"sql(
CREATE INDEX runs_by_state ON runs (state, job_id, stage, idx);
CREATE INDEX jobs_by_state ON jobs (state, kind);
)sql",
    // 2 -> 3: where a run runs when it is not on a worker thread: its Slurm array task ("JOBID_TASK"), or
    // "batch:TOKEN" between the claim and sbatch's answer, so that a restart finds the task again.
    R"sql(
ALTER TABLE runs ADD COLUMN executor_task TEXT;
ALTER TABLE runs ADD COLUMN task_failures INTEGER NOT NULL DEFAULT 0;  -- Slurm tasks that ended without a result
)sql",
};

constexpr const char* kJobColumns =
    "id, kind, name, priority, state, stage, request, planned_runs, created_at, coalesce(started_at, ''), "
    "coalesce(finished_at, ''), coalesce(error, ''), coalesce(result, ''), engine_version";

JobRow read_job(const Statement& s) {
  JobRow job;
  job.id = s.integer(0);
  job.kind = parse_kind(s.text(1)).value_or(JobKind::Repose);
  job.name = s.text(2);
  job.priority = s.integer(3);
  job.state = parse_job_state(s.text(4)).value_or(JobState::Failed);
  job.stage = s.text(5);
  job.request = s.text(6);
  job.planned_runs = s.integer(7);
  job.created_at = s.text(8);
  job.started_at = s.text(9);
  job.finished_at = s.text(10);
  job.error = s.text(11);
  job.result = s.text(12);
  job.engine_version = s.text(13);
  return job;
}

constexpr const char* kRunColumns =
    "id, job_id, stage, idx, state, parameters, seed, input, point, coalesce(engine_version, ''), "
    "coalesce(started_at, ''), coalesce(finished_at, ''), coalesce(error, ''), wall_time, angle_deg, "
    "slope_fit_angle_deg, heap, attempts, "
    // The reason is in the stored result (result.json's heap_reason); read it there rather than keep a copy.
    "coalesce(CASE WHEN json_valid(result) THEN json_extract(result, '$.heap_reason') END, ''), "
    "coalesce(executor_task, ''), task_failures";

RunRow read_run(const Statement& s) {
  RunRow run;
  run.id = s.integer(0);
  run.job_id = s.integer(1);
  run.stage = s.text(2);
  run.index = s.integer(3);
  run.state = parse_run_state(s.text(4)).value_or(RunState::Failed);
  run.parameters = s.text(5);
  run.seed = s.integer(6);
  run.input = s.text(7);
  run.point = s.text(8);
  run.engine_version = s.text(9);
  run.started_at = s.text(10);
  run.finished_at = s.text(11);
  run.error = s.text(12);
  run.wall_time = s.real(13);
  run.angle_deg = s.real(14);
  run.slope_fit_angle_deg = s.real(15);
  run.heap = s.integer(16) != 0;
  run.attempts = s.integer(17);
  run.heap_reason = s.text(18);
  run.executor_task = s.text(19);
  run.task_failures = s.integer(20);
  return run;
}

void insert_runs(Database& db, std::int64_t job_id, const std::vector<RunPlan>& runs) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Statement s(db,
                "INSERT INTO runs (job_id, stage, idx, state, parameters, seed, input, point) "
                "VALUES (?, ?, ?, 'queued', ?, ?, ?, ?)");
    s.bind(1, job_id).bind(2, runs[i].stage).bind(3, static_cast<std::int64_t>(i)).bind(4, runs[i].parameters);
    s.bind(5, runs[i].seed).bind(6, runs[i].input).bind(7, runs[i].point).run();
  }
}

}  // namespace

int current_schema_version() { return static_cast<int>(kMigrations.size()); }

Store::Store(const std::string& path, OpenMode mode) : db_(path, mode) { migrate(); }

void Store::migrate() {
  std::lock_guard lock(mutex_);
  if (db_.read_only()) {
    int version = 0;
    try {
      version = schema_version();
    } catch (const StoreError& error) {
      throw StoreError(std::string("the database is read-only (") + db_.read_only_reason() +
                       ") and holds no ballast schema: " + error.what());
    }
    if (version != current_schema_version()) {
      throw StoreError("the database has schema version " + std::to_string(version) + " and this build reads " +
                       std::to_string(current_schema_version()) + ", but it is read-only (" +
                       db_.read_only_reason() + "), so it cannot be migrated: serve a writable copy, or use a " +
                       (version > current_schema_version() ? "newer" : "matching") + " ballast");
    }
    return;
  }
  db_.execute("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  int version = schema_version();
  if (version > current_schema_version()) {
    throw StoreError("the database has schema version " + std::to_string(version) + ", newer than this build's " +
                     std::to_string(current_schema_version()) + ": use a newer ballast");
  }
  while (version < current_schema_version()) {
    transaction([&] {
      db_.execute(kMigrations[static_cast<std::size_t>(version)]);
      db_.execute("DELETE FROM schema_version");
      Statement(db_, "INSERT INTO schema_version (version) VALUES (?)").bind(1, std::int64_t{version + 1}).run();
    });
    ++version;
  }
}

int Store::schema_version() {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT coalesce(max(version), 0) FROM schema_version");
  s.step();
  return static_cast<int>(s.integer(0));
}

void Store::transaction(const std::function<void()>& body) {
  std::lock_guard lock(mutex_);
  if (depth_ > 0) {
    body();
    return;
  }
  db_.execute("BEGIN IMMEDIATE");
  ++depth_;
  try {
    body();
    db_.execute("COMMIT");
    --depth_;
  } catch (...) {
    --depth_;
    try {
      db_.execute("ROLLBACK");
    } catch (const StoreError&) {
      // SQLite rolls back by itself after some errors; the original error is the one to report.
    }
    throw;
  }
}

std::int64_t Store::create_job(JobKind kind, const std::string& name, std::int64_t priority,
                               const std::string& request, const std::string& stage, std::int64_t planned_runs,
                               const std::vector<RunPlan>& runs, const std::string& engine_version) {
  std::int64_t id = 0;
  transaction([&] {
    Statement s(db_,
                "INSERT INTO jobs (kind, name, priority, state, stage, request, planned_runs, created_at, "
                "engine_version) VALUES (?, ?, ?, 'queued', ?, ?, ?, ?, ?)");
    s.bind(1, std::string(kind_name(kind))).bind(2, name).bind(3, priority).bind(4, stage).bind(5, request);
    s.bind(6, planned_runs).bind(7, utc_now()).bind(8, engine_version).run();
    id = db_.last_insert_id();
    insert_runs(db_, id, runs);
  });
  return id;
}

namespace {
void refuse_taken_id(Database& db, const std::string& table, std::int64_t id, const std::string& what) {
  Statement s(db, "SELECT count(*) FROM " + table + " WHERE id = ?");
  s.bind(1, id).step();
  if (s.integer(0) > 0) {
    throw Conflict(what + " " + std::to_string(id) + " is already in this database: restore into a new database");
  }
}

std::optional<std::string> text_or_null(const std::string& text) {
  return text.empty() ? std::nullopt : std::optional<std::string>(text);
}
}  // namespace

void Store::restore_job(const RestoredJob& restored) {
  const JobRow& j = restored.job;
  transaction([&] {
    refuse_taken_id(db_, "jobs", j.id, "job");
    Statement s(db_,
                "INSERT INTO jobs (id, kind, name, priority, state, stage, request, planned_runs, created_at, "
                "started_at, finished_at, error, result, engine_version) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, j.id).bind(2, std::string(kind_name(j.kind))).bind(3, j.name).bind(4, j.priority);
    s.bind(5, std::string(state_name(j.state))).bind(6, j.stage).bind(7, j.request).bind(8, j.planned_runs);
    s.bind(9, j.created_at).bind(10, text_or_null(j.started_at)).bind(11, text_or_null(j.finished_at));
    s.bind(12, text_or_null(j.error)).bind(13, text_or_null(j.result)).bind(14, j.engine_version).run();
    for (const RestoredJob::Run& run : restored.runs) {
      const RunRow& r = run.row;
      refuse_taken_id(db_, "runs", r.id, "run");
      // Nothing runs it here yet: a run that was running there waits in the queue (and resumes from its
      // checkpoint, when one came with it).
      const bool finished = run.outcome.has_value();
      Statement insert(db_,
                       "INSERT INTO runs (id, job_id, stage, idx, state, parameters, seed, input, point, "
                       "engine_version, started_at, attempts) VALUES (?, ?, ?, ?, 'queued', ?, ?, ?, ?, ?, ?, ?)");
      insert.bind(1, r.id).bind(2, j.id).bind(3, r.stage).bind(4, r.index).bind(5, r.parameters).bind(6, r.seed);
      insert.bind(7, r.input).bind(8, r.point).bind(9, text_or_null(finished ? r.engine_version : ""));
      insert.bind(10, text_or_null(finished ? r.started_at : "")).bind(11, r.attempts).run();
      if (finished) {
        record_run(r.id, *run.outcome);
        // record_run stamps the time of recording; the restored run keeps the time it finished.
        Statement(db_, "UPDATE runs SET finished_at = ? WHERE id = ?").bind(1, r.finished_at).bind(2, r.id).run();
      }
    }
    if (restored.surface) {
      SurfaceRow surface = *restored.surface;
      surface.job_id = j.id;
      save_surface(surface);
      Statement(db_, "UPDATE surfaces SET created_at = ? WHERE job_id = ?")
          .bind(1, surface.created_at)
          .bind(2, j.id)
          .run();
    }
    if (restored.lab_set) {
      const LabSetRow& lab = *restored.lab_set;
      save_lab_set(j.id, lab.data, static_cast<std::size_t>(lab.n), lab.mean_deg, lab.sd_deg, lab.se_deg);
    }
  });
}

void Store::add_stage(std::int64_t job_id, const std::string& stage, const std::vector<RunPlan>& runs) {
  transaction([&] {
    Statement(db_, "UPDATE jobs SET stage = ? WHERE id = ?").bind(1, stage).bind(2, job_id).run();
    insert_runs(db_, job_id, runs);
  });
}

std::optional<JobRow> Store::job(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

std::pair<std::vector<JobRow>, std::int64_t> Store::jobs(const JobQuery& query) {
  std::lock_guard lock(mutex_);
  const std::string where = " WHERE (?1 IS NULL OR state = ?1) AND (?2 IS NULL OR kind = ?2)";
  const auto bind_filter = [&](Statement& s) {
    s.bind(1, query.state ? std::optional<std::string>(state_name(*query.state)) : std::nullopt);
    s.bind(2, query.kind ? std::optional<std::string>(kind_name(*query.kind)) : std::nullopt);
  };
  Statement s(db_, std::string("SELECT ") + kJobColumns + " FROM jobs" + where + " ORDER BY id DESC LIMIT ?3 OFFSET ?4");
  bind_filter(s);
  s.bind(3, query.limit).bind(4, query.offset);
  std::vector<JobRow> rows;
  while (s.step()) rows.push_back(read_job(s));
  Statement count(db_, "SELECT count(*) FROM jobs" + where);
  bind_filter(count);
  count.step();
  return {rows, count.integer(0)};
}

std::vector<RunRow> Store::runs_of(std::int64_t job_id) {
  std::lock_guard lock(mutex_);
  // Stages in the order a job makes them: "design" sorts before "verification", "single" is alone.
  Statement s(db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE job_id = ? ORDER BY stage, idx");
  s.bind(1, job_id);
  std::vector<RunRow> rows;
  while (s.step()) rows.push_back(read_run(s));
  return rows;
}

std::optional<RunRow> Store::run(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_run(s);
}

std::string Store::run_result(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT coalesce(result, '') FROM runs WHERE id = ?");
  s.bind(1, id);
  return s.step() ? s.text(0) : std::string();
}

std::pair<std::int64_t, std::int64_t> Store::run_counts() {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT coalesce(sum(state = 'queued'), 0), coalesce(sum(state = 'running'), 0) FROM runs "
              "WHERE state IN ('queued', 'running')");
  s.step();
  return {s.integer(0), s.integer(1)};
}

std::int64_t Store::unfinished_jobs() {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT count(*) FROM jobs WHERE state IN ('queued', 'running')");
  s.step();
  return s.integer(0);
}

std::optional<RunRow> Store::claim_next_run(const std::string& engine_version) {
  std::vector<RunRow> claimed = claim_stage_runs(engine_version, 1, "");
  if (claimed.empty()) return std::nullopt;
  return claimed.front();
}

std::vector<RunRow> Store::claim_stage_runs(const std::string& engine_version, std::int64_t max_runs,
                                            const std::string& executor_task) {
  std::vector<RunRow> claimed;
  transaction([&] {
    Statement first(db_,
                    "SELECT r.job_id, r.stage FROM runs r JOIN jobs j ON j.id = r.job_id WHERE r.state = 'queued' "
                    "AND j.state IN ('queued', 'running') ORDER BY j.priority DESC, j.id, r.stage, r.idx LIMIT 1");
    if (!first.step()) return;
    const std::int64_t job_id = first.integer(0);
    const std::string stage = first.text(1);
    Statement s(db_, "SELECT id FROM runs WHERE job_id = ? AND stage = ? AND state = 'queued' ORDER BY idx LIMIT ?");
    s.bind(1, job_id).bind(2, stage).bind(3, max_runs);
    std::vector<std::int64_t> ids;
    while (s.step()) ids.push_back(s.integer(0));
    const std::string now = utc_now();
    for (std::int64_t id : ids) {
      Statement(db_,
                "UPDATE runs SET state = 'running', started_at = ?, engine_version = ?, attempts = attempts + 1, "
                "executor_task = ? WHERE id = ?")
          .bind(1, now)
          .bind(2, engine_version)
          .bind(3, text_or_null(executor_task))
          .bind(4, id)
          .run();
      claimed.push_back(*run(id));
    }
    Statement(db_,
              "UPDATE jobs SET state = 'running', started_at = coalesce(started_at, ?) WHERE id = ? AND "
              "state = 'queued'")
        .bind(1, now)
        .bind(2, job_id)
        .run();
  });
  return claimed;
}

void Store::set_executor_task(std::int64_t run_id, const std::string& executor_task) {
  transaction([&] {
    Statement(db_, "UPDATE runs SET executor_task = ? WHERE id = ?")
        .bind(1, text_or_null(executor_task))
        .bind(2, run_id)
        .run();
  });
}

std::vector<RunRow> Store::runs_in_executor() {
  std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT ") + kRunColumns +
                       " FROM runs WHERE state = 'running' AND executor_task IS NOT NULL ORDER BY id");
  std::vector<RunRow> rows;
  while (s.step()) rows.push_back(read_run(s));
  return rows;
}

void Store::record_run(std::int64_t run_id, const RunOutcome& o) {
  transaction([&] {
    Statement s(db_,
                "UPDATE runs SET state = ?, finished_at = ?, error = ?, wall_time = ?, angle_deg = ?, "
                "slope_fit_angle_deg = ?, heap = ?, result = ? WHERE id = ?");
    s.bind(1, std::string(state_name(o.state))).bind(2, utc_now());
    s.bind(3, o.error.empty() ? std::optional<std::string>() : o.error).bind(4, o.wall_time);
    s.bind(5, o.angle_deg).bind(6, o.slope_fit_angle_deg).bind(7, std::int64_t{o.heap ? 1 : 0});
    s.bind(8, o.result.empty() ? std::optional<std::string>() : o.result).bind(9, run_id).run();
    Statement(db_, "DELETE FROM measurements WHERE run_id = ?").bind(1, run_id).run();
    for (std::size_t d = 0; d < o.base_radii.size(); ++d) {
      Statement m(db_,
                  "INSERT INTO measurements (run_id, direction, base_radius, direction_angle_deg, "
                  "slope_fit_angle_deg, apex_height) VALUES (?, ?, ?, ?, ?, ?)");
      m.bind(1, run_id).bind(2, static_cast<std::int64_t>(d)).bind(3, o.base_radii[d]);
      m.bind(4, d < o.direction_angles_deg.size() && o.heap ? std::optional<double>(o.direction_angles_deg[d])
                                                            : std::nullopt);
      m.bind(5, d < o.slope_fit_angles_deg.size() ? o.slope_fit_angles_deg[d] : std::nullopt);
      m.bind(6, o.apex_height).run();
    }
  });
}

namespace {
// A running run whose job was cancelled meanwhile is cancelled, not queued: queued under a final job it would
// never be taken and would count as waiting for ever. `which` narrows the running runs ("1" for all).
std::int64_t requeue_running(Database& db, const std::string& which, std::optional<std::int64_t> run_id) {
  Statement cancel(
      db,
      "UPDATE runs SET state = 'cancelled', finished_at = ?1, error = 'cancelled' WHERE state = 'running' "
      "AND " +
          which + " AND job_id IN (SELECT id FROM jobs WHERE state NOT IN ('queued', 'running'))");
  cancel.bind(1, utc_now());
  if (run_id) cancel.bind(2, *run_id);
  cancel.run();
  Statement requeue(db, "UPDATE runs SET state = 'queued', started_at = NULL, executor_task = NULL WHERE state = "
                       "'running' AND " + which);
  if (run_id) requeue.bind(2, *run_id);
  requeue.run();
  return db.changes();
}
}  // namespace

void Store::requeue_after_task_end(std::int64_t run_id, bool count_failure) {
  transaction([&] {
    // Its job cancelled meanwhile (a cancel while sbatch or scontrol answered): cancelled, not queued for ever.
    Statement(db_,
              "UPDATE runs SET state = 'cancelled', finished_at = ?, error = 'cancelled', executor_task = NULL "
              "WHERE id = ? AND state = 'running' AND job_id IN (SELECT id FROM jobs WHERE state NOT IN "
              "('queued', 'running'))")
        .bind(1, utc_now())
        .bind(2, run_id)
        .run();
    Statement(db_,
              "UPDATE runs SET state = 'queued', started_at = NULL, executor_task = NULL, task_failures = "
              "task_failures + ? WHERE id = ? AND state = 'running'")
        .bind(1, std::int64_t{count_failure ? 1 : 0})
        .bind(2, run_id)
        .run();
  });
}

void Store::requeue_run(std::int64_t run_id) {
  transaction([&] { requeue_running(db_, "id = ?2", run_id); });
}

std::int64_t Store::requeue_interrupted_runs(bool keep_executor_runs) {
  std::int64_t requeued = 0;
  transaction([&] {
    requeued = requeue_running(db_, keep_executor_runs ? "executor_task IS NULL" : "1", std::nullopt);
  });
  return requeued;
}

void Store::finish_job(std::int64_t job_id, JobState state, const std::string& result, const std::string& error) {
  transaction([&] {
    Statement s(db_, "UPDATE jobs SET state = ?, finished_at = ?, result = ?, error = ? WHERE id = ?");
    s.bind(1, std::string(state_name(state))).bind(2, utc_now());
    s.bind(3, result.empty() ? std::optional<std::string>() : result);
    s.bind(4, error.empty() ? std::optional<std::string>() : error).bind(5, job_id).run();
  });
}

std::vector<std::int64_t> Store::cancel_job(std::int64_t job_id) {
  std::vector<std::int64_t> running;
  transaction([&] {
    const auto row = job(job_id);
    if (!row) throw NotFound("job " + std::to_string(job_id) + " does not exist");
    if (is_final(row->state)) {
      throw Conflict("job " + std::to_string(job_id) + " is already " + state_name(row->state) +
                     " and cannot be cancelled");
    }
    Statement s(db_, "SELECT id FROM runs WHERE job_id = ? AND state = 'running'");
    s.bind(1, job_id);
    while (s.step()) running.push_back(s.integer(0));
    const std::string now = utc_now();
    Statement(db_, "UPDATE runs SET state = 'cancelled', finished_at = ? WHERE job_id = ? AND state = 'queued'")
        .bind(1, now)
        .bind(2, job_id)
        .run();
    Statement(db_, "UPDATE jobs SET state = 'cancelled', finished_at = ?, error = 'cancelled by request' WHERE id = ?")
        .bind(1, now)
        .bind(2, job_id)
        .run();
  });
  return running;
}

std::vector<std::int64_t> Store::stalled_jobs() {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT j.id FROM jobs j WHERE j.state IN ('queued', 'running') AND NOT EXISTS (SELECT 1 FROM runs r "
              "WHERE r.job_id = j.id AND r.stage = j.stage AND r.state IN ('queued', 'running')) ORDER BY j.id");
  std::vector<std::int64_t> ids;
  while (s.step()) ids.push_back(s.integer(0));
  return ids;
}

void Store::save_surface(const SurfaceRow& r) {
  transaction([&] {
    Statement s(db_,
                "INSERT OR REPLACE INTO surfaces (job_id, response, terms, coefficients, anova, statistics, "
                "selection, optimum, grid, data, created_at, engine_version) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                "?, ?)");
    s.bind(1, r.job_id).bind(2, r.response).bind(3, r.terms).bind(4, r.coefficients).bind(5, r.anova);
    s.bind(6, r.statistics).bind(7, r.selection).bind(8, r.optimum).bind(9, r.grid).bind(10, r.data);
    s.bind(11, utc_now()).bind(12, r.engine_version).run();
  });
}

std::optional<SurfaceRow> Store::surface(std::int64_t job_id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT job_id, response, terms, coefficients, anova, statistics, selection, optimum, grid, data, "
              "created_at, engine_version FROM surfaces WHERE job_id = ?");
  s.bind(1, job_id);
  if (!s.step()) return std::nullopt;
  SurfaceRow r;
  r.job_id = s.integer(0);
  r.response = s.text(1);
  r.terms = s.text(2);
  r.coefficients = s.text(3);
  r.anova = s.text(4);
  r.statistics = s.text(5);
  r.selection = s.text(6);
  r.optimum = s.text(7);
  r.grid = s.text(8);
  r.data = s.text(9);
  r.created_at = s.text(10);
  r.engine_version = s.text(11);
  return r;
}

void Store::save_lab_set(std::int64_t job_id, const std::string& data, std::size_t n, double mean_deg,
                         double sd_deg, double se_deg) {
  transaction([&] {
    Statement s(db_,
                "INSERT INTO lab_sets (job_id, data, n, mean_deg, sd_deg, se_deg, created_at) VALUES (?, ?, ?, ?, "
                "?, ?, ?)");
    s.bind(1, job_id).bind(2, data).bind(3, static_cast<std::int64_t>(n)).bind(4, mean_deg).bind(5, sd_deg);
    s.bind(6, se_deg).bind(7, utc_now()).run();
  });
}

std::optional<LabSetRow> Store::lab_set(std::int64_t job_id) {
  std::lock_guard lock(mutex_);
  Statement s(
      db_,
      "SELECT id, job_id, data, n, mean_deg, sd_deg, se_deg, created_at FROM lab_sets WHERE job_id = ? "
      "ORDER BY id DESC LIMIT 1");
  s.bind(1, job_id);
  if (!s.step()) return std::nullopt;
  LabSetRow r;
  r.id = s.integer(0);
  r.job_id = s.integer(1);
  r.data = s.text(2);
  r.n = s.integer(3);
  r.mean_deg = s.real(4).value_or(0.0);
  r.sd_deg = s.real(5).value_or(0.0);
  r.se_deg = s.real(6).value_or(0.0);
  r.created_at = s.text(7);
  return r;
}

std::int64_t Store::count_rows(const std::string& table) {
  static const std::array<const char*, 5> kTables = {"jobs", "runs", "measurements", "surfaces", "lab_sets"};
  bool known = false;
  for (const char* name : kTables) known = known || table == name;
  if (!known) throw StoreError("no table '" + table + "'");
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT count(*) FROM " + table);
  s.step();
  return s.integer(0);
}

}  // namespace ballast::jobs
