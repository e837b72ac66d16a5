// run, status, query, export: the job queue and the results database (docs/campaign.md,
// docs/database.md).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/errors.h"
#include "db/queue.h"
#include "db/results.h"
#include "runner/child_process.h"
#include "runner/local_backend.h"
#include "runner/slurm_backend.h"
#include "runner/spec_schema.h"
#include "runner/stop_signal.h"
#include "runner/submit.h"
#include "runner/verify.h"

namespace shearlab::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RunArgs {
  int workers = 1;
  std::string backend = "local";
  std::string jobs_dir;
  std::string job_command;
  double lease_s = 30;
  std::string campaign;
  int max_jobs = -1;
  bool no_wait = false;
  bool retry_failed = false;
  std::string progress = "auto";
  bool slurm_wait = false;
  std::vector<std::string> sbatch_args;
};

std::string default_jobs_dir(const std::string& db_path) {
  return (fs::absolute(db_path).parent_path() / "jobs").string();
}

std::optional<std::string> opt(const std::string& s) {
  return s.empty() ? std::nullopt : std::optional(s);
}

std::string fmt(const char* f, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

void print_counts(db::Database& database) {
  std::cout << fmt("%-24s %8s %8s %8s %8s %11s\n", "campaign", "pending", "running", "done",
                   "failed", "superseded");
  for (const auto& c : db::state_counts(database)) {
    std::cout << fmt("%-24s %8d %8d %8d %8d %11d\n", c.campaign.c_str(), c.pending, c.running,
                     c.done, c.failed, c.superseded);
  }
}

// Renders one SQLite value for a table or CSV cell. REALs as the shortest text that reads
// back to the same double: SQLite's own text keeps 15 digits and loses the last bits.
std::string cell(const db::Statement& s, int i) {
  if (s.is_null(i)) return "";
  if (s.column_type(i) == 2) {  // SQLITE_FLOAT
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, s.column_double(i));
    return std::string(buf, r.ptr);
  }
  return s.column_text(i);
}

// A --campaign that names no campaign would select nothing and look like success.
void require_campaign(db::Database& database, const std::string& name) {
  if (name.empty()) return;
  db::Statement s(database, "SELECT 1 FROM campaigns WHERE name = ?1");
  s.bind(1, name);
  if (s.step()) return;
  std::string known;
  db::Statement all(database, "SELECT name FROM campaigns ORDER BY name LIMIT 20");
  while (all.step()) known += (known.empty() ? "" : ", ") + all.column_text(0);
  throw InputError("command line", "--campaign",
                   "no campaign '" + name + "' in " + database.file().string() +
                       (known.empty() ? " (none submitted)" : " (campaigns: " + known + ")"));
}

json value_of(const db::Statement& s, int i) {
  switch (s.column_type(i)) {
    case 1:  // SQLITE_INTEGER
      return s.column_int(i);
    case 2:  // SQLITE_FLOAT
      return s.column_double(i);
    case 5:  // SQLITE_NULL
      return nullptr;
    default:
      return s.column_text(i);
  }
}

std::string csv_cell(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string s = "\"";
  for (char c : v) s += c == '"' ? std::string("\"\"") : std::string(1, c);
  return s + "\"";
}

void print_statement(db::Statement& s, bool as_json) {
  const int n = s.column_count();
  if (as_json) {
    json rows = json::array();
    while (s.step()) {
      json row = json::object();
      for (int i = 0; i < n; ++i) row[s.column_name(i)] = value_of(s, i);
      rows.push_back(row);
    }
    std::cout << rows.dump(2) << '\n';
    return;
  }
  for (int i = 0; i < n; ++i) std::cout << (i ? "\t" : "") << s.column_name(i);
  std::cout << '\n';
  while (s.step()) {
    for (int i = 0; i < n; ++i) std::cout << (i ? "\t" : "") << cell(s, i);
    std::cout << '\n';
  }
}

// CLI::Range lets NaN through (every comparison with it is false): a NaN lease made
// lease_expires NULL, and a crashed worker's job was never reclaimed.
CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "[" + fmt("%g", lo) + ", " + fmt("%g", hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi)
          return "'" + text + "' is not a finite number in " + range;
        return {};
      },
      "FINITE in " + range);
}

bool is_finite_number(const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(x);
}

// The path must be a scalar field of the test spec and the value of its type: a misspelt
// path or a word for a number matched nothing, silently.
void check_param(const db::JobFilter::Param& p, const std::string& text) {
  using runner::FieldType;
  const auto* field = runner::find_spec_field(p.path);
  if (!field) {
    throw InputError("command line", "--param",
                     "'" + p.path + "' (in '" + text +
                         "') is not a field of the test spec (docs/campaign.md lists them)");
  }
  const auto is_choice = [&] {
    return std::find(field->choices.begin(), field->choices.end(), p.value) != field->choices.end();
  };
  const auto choices = [&] {
    std::string c;
    for (const auto& x : field->choices) c += (c.empty() ? "" : ", ") + x;
    return c;
  };
  switch (field->type) {
    case FieldType::number:
    case FieldType::integer:
    case FieldType::number_or_null:
      if (!is_finite_number(p.value))
        throw InputError("command line", "--param", p.path + ": '" + p.value + "' is not a number");
      break;
    case FieldType::number_or_choice:
      if (!is_finite_number(p.value) && !is_choice())
        throw InputError(
            "command line", "--param",
            p.path + ": '" + p.value + "' is neither a number nor one of " + choices());
      break;
    case FieldType::choice:
      if (!is_choice())
        throw InputError("command line", "--param",
                         p.path + ": '" + p.value + "' is not one of " + choices());
      break;
    case FieldType::string:
      break;
    case FieldType::number_array:
    case FieldType::integer_array:
      throw InputError("command line", "--param",
                       p.path + " is an array; --param compares single values");
  }
}

db::JobFilter::Param parse_param(const std::string& text) {
  for (const char* op : {">=", "<=", "!=", "=", "<", ">"}) {
    const auto pos = text.find(op);
    if (pos != std::string::npos && pos > 0) {
      db::JobFilter::Param p{text.substr(0, pos), op, text.substr(pos + std::string(op).size())};
      check_param(p, text);
      return p;
    }
  }
  throw InputError("command line", "--param",
                   "'" + text + "' is not PATH=VALUE (or != < <= > >=), e.g. shear.csr>=0.12");
}

void register_run(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run queued jobs with local workers or on Slurm");
  cmd->add_option("--workers,-j", a->workers, "local worker threads, or Slurm tasks at a time")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_option("--backend", a->backend, "local or slurm")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  cmd->add_option("--jobs-dir", a->jobs_dir, "job folders (default: jobs/ beside the database)");
  cmd->add_option("--job-command", a->job_command,
                  "job program instead of `shearlab sim` ({spec} and {out} are replaced, else SPEC "
                  "--out DIR is appended)");
  cmd->add_option("--lease-s", a->lease_s, "lease a worker renews every third of it")
      ->check(finite_range(0.5, 86400.0))
      ->capture_default_str();
  cmd->add_option("--campaign", a->campaign, "only this campaign's jobs");
  cmd->add_option("--max-jobs", a->max_jobs, "stop each worker after this many jobs")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  cmd->add_flag("--no-wait", a->no_wait,
                "leave when nothing is claimable, even if others still run jobs");
  cmd->add_flag("--retry-failed", a->retry_failed,
                "put failed jobs back to pending first (attempts reset)");
  cmd->add_option("--progress", a->progress, "auto (bars on a terminal), bars, plain or none")
      ->check(CLI::IsMember({"auto", "bars", "plain", "none"}))
      ->capture_default_str();
  cmd->add_flag("--wait", a->slurm_wait,
                "slurm: wait until the array has run (and resubmit retries)");
  cmd->add_option("--sbatch-arg", a->sbatch_args, "slurm: extra sbatch argument (repeatable)");
  cmd->callback([a, &ctx] {
    const auto jobs_dir = a->jobs_dir.empty() ? default_jobs_dir(ctx.db_path) : a->jobs_dir;
    if (!fs::exists(ctx.db_path)) {
      throw InputError(ctx.db_path, "",
                       "no such database: submit a campaign first (shearlab campaign submit FILE)");
    }
    auto database = runner::open_results_database(ctx.db_path);
    require_campaign(database, a->campaign);
    if (a->retry_failed)
      std::cout << db::retry_failed(database, opt(a->campaign), db::unix_now())
                << " failed jobs back to pending\n";
    const auto command = runner::split_command(a->job_command);
    if (a->backend == "slurm") {
      runner::SlurmRunOptions o;
      o.db_path = ctx.db_path;
      o.jobs_dir = jobs_dir;
      o.job_command = command;
      o.campaign = opt(a->campaign);
      o.concurrency = a->workers;
      o.lease_s = a->lease_s;
      o.sbatch_args = a->sbatch_args;
      o.wait = a->slurm_wait;
      const auto ids = runner::run_on_slurm(database, o);
      if (ids.empty()) std::cout << "nothing pending\n";
    } else {
      runner::LocalRunOptions o;
      o.workers = a->workers;
      o.worker.db_path = ctx.db_path;
      o.worker.jobs_dir = jobs_dir;
      o.worker.job_command = command;
      o.worker.lease_s = a->lease_s;
      o.worker.campaign = opt(a->campaign);
      o.worker.max_jobs = a->max_jobs;
      o.worker.wait_for_running = !a->no_wait;
      o.progress = a->progress == "bars"    ? runner::ProgressMode::bars
                   : a->progress == "plain" ? runner::ProgressMode::plain
                   : a->progress == "none"  ? runner::ProgressMode::none
                                            : runner::ProgressMode::automatic;
      const auto s = runner::run_local(o);
      std::cout << "run: " << s.done << " done, " << s.retried << " to retry, " << s.failed
                << " failed";
      if (s.released) std::cout << ", " << s.released << " stopped (resumable)";
      if (s.lost) std::cout << ", " << s.lost << " lost their lease";
      std::cout << '\n';
      if (const int sig = runner::stop_signal_number()) ctx.exit_code = 128 + sig;
    }
    if (ctx.exit_code == 0) {
      for (const auto& c : db::state_counts(database)) {
        // Jobs of no campaign (superseded before failed ones were) are nobody's failure.
        if (c.campaign == "(no campaign)") continue;
        if ((a->campaign.empty() || c.campaign == a->campaign) && c.failed > 0) ctx.exit_code = 1;
      }
    }
  });
}

struct StatusArgs {
  std::string campaign;
  bool verify = false;
  bool slurm = false;
};

void register_status(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<StatusArgs>();
  auto* cmd =
      app.add_subcommand("status", "Show the state of campaigns and jobs (and Slurm's view)");
  cmd->add_option("--campaign", a->campaign, "only this campaign");
  cmd->add_flag("--verify", a->verify,
                "check every artifact's size and SHA-256 (exit 1 on a problem)");
  cmd->add_flag("--slurm", a->slurm, "show Slurm's view even if no array is recorded");
  cmd->callback([a, &ctx] {
    if (!fs::exists(ctx.db_path)) throw InputError(ctx.db_path, "", "no such database");
    db::Database database(ctx.db_path, db::Database::Mode::read_only);
    require_campaign(database, a->campaign);
    print_counts(database);
    const double now = db::unix_now();
    db::JobFilter f;
    f.campaign = opt(a->campaign);
    f.state = "running";
    auto running = db::list_jobs(database, f);
    if (!running.empty()) std::cout << "\nrunning:\n";
    for (const auto& j : running) {
      std::cout << fmt(
          "  %-24s attempt %d/%d  %s  heartbeat %.0f s ago%s\n", j.test_id.c_str(), j.attempts,
          j.max_attempts, j.owner.value_or("?").c_str(), now - j.heartbeat.value_or(now),
          j.lease_expires && *j.lease_expires < now ? "  (lease expired: will be reclaimed)" : "");
    }
    f.state = "failed";
    auto failed = db::list_jobs(database, f);
    if (!failed.empty()) std::cout << "\nfailed:\n";
    for (const auto& j : failed) {
      auto err = j.error.value_or("");
      if (err.size() > 160) err = err.substr(0, 160) + "...";
      for (auto& c : err) {
        if (c == '\n') c = ' ';
      }
      std::cout << "  " << j.test_id << " (" << j.attempts << " attempts): " << err << '\n';
    }
    const auto arrays = runner::recorded_arrays(database, 5);
    if ((a->slurm || !arrays.empty()) && runner::slurm_available()) {
      std::cout << "\nSlurm (squeue/scontrol):\n";
      if (arrays.empty()) std::cout << "  no array submitted from this database\n";
      for (const auto& id : arrays) {
        std::map<std::string, int> by_state;
        for (const auto& t : runner::slurm_tasks(id)) ++by_state[t.state];
        std::cout << "  array " << id << ":";
        if (by_state.empty())
          std::cout << " unknown to Slurm now (finished more than MinJobAge ago)";
        for (const auto& [state, n] : by_state) std::cout << ' ' << n << ' ' << state;
        std::cout << '\n';
      }
    }
    if (a->verify) {
      const auto problems = runner::verify_artifacts(database, opt(a->campaign));
      std::cout << "\nartifacts: "
                << (problems.empty() ? "all present, sizes and SHA-256 match" : "PROBLEMS") << '\n';
      for (const auto& p : problems)
        std::cout << "  " << p.test_id << ": " << p.path << ": " << p.problem << '\n';
      if (!problems.empty()) ctx.exit_code = 1;
    }
  });
}

struct QueryArgs {
  std::string campaign, test_id, state, sql;
  std::vector<std::string> params;
  bool as_json = false;
};

void register_query(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<QueryArgs>();
  auto* cmd = app.add_subcommand(
      "query", "List jobs by campaign, test id, state, parameter; or read-only SQL");
  cmd->add_option("--campaign", a->campaign, "campaign name");
  cmd->add_option("--test-id", a->test_id, "test id, glob pattern (DEM-CSS-*)");
  cmd->add_option("--state", a->state, "pending, running, done, failed, superseded")
      ->check(CLI::IsMember({"pending", "running", "done", "failed", "superseded"}));
  cmd->add_option("--param", a->params,
                  "spec condition PATH=VALUE, or != < <= > >= (e.g. shear.csr>=0.12)");
  cmd->add_option("--sql", a->sql,
                  "read-only SQL on a read-only connection (tables: docs/database.md)");
  cmd->add_flag("--json", a->as_json, "JSON instead of tab-separated text");
  cmd->callback([a, &ctx] {
    if (!fs::exists(ctx.db_path)) throw InputError(ctx.db_path, "", "no such database");
    db::Database database(ctx.db_path, db::Database::Mode::read_only);
    require_campaign(database, a->campaign);
    if (!a->sql.empty()) {
      try {
        auto s = db::Statement::read_only_query(database, a->sql);
        print_statement(s, a->as_json);
      } catch (const InputError& e) {
        throw InputError("command line", "--sql", e.message());
      } catch (const RuntimeError& e) {
        throw InputError("command line", "--sql", e.what());
      }
      return;
    }
    db::JobFilter f;
    f.campaign = opt(a->campaign);
    f.test_id = opt(a->test_id);
    f.state = opt(a->state);
    for (const auto& p : a->params) f.params.push_back(parse_param(p));
    const auto rows = db::list_jobs(database, f);
    if (a->as_json) {
      json out = json::array();
      for (const auto& r : rows) {
        out.push_back({{"job_hash", r.job_hash},
                       {"test_id", r.test_id},
                       {"protocol", r.protocol},
                       {"state", r.state},
                       {"attempts", r.attempts},
                       {"campaigns", r.campaigns},
                       {"error", r.error ? json(*r.error) : json()},
                       {"out_dir", r.out_dir ? json(*r.out_dir) : json()},
                       {"spec", json::parse(r.spec_json)}});
      }
      std::cout << out.dump(2) << '\n';
      return;
    }
    std::cout << "test_id\tprotocol\tstate\tattempts\tcampaigns\tjob_hash\n";
    for (const auto& r : rows) {
      std::cout << r.test_id << '\t' << r.protocol << '\t' << r.state << '\t' << r.attempts << '\t'
                << r.campaigns << '\t' << r.job_hash.substr(0, 12) << '\n';
    }
  });
}

struct ExportArgs {
  bool csv = false, as_json = false;
  std::string campaign, out;
};

void register_export(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<ExportArgs>();
  auto* cmd = app.add_subcommand("export", "Export results as CSV or JSON");
  auto* csv = cmd->add_flag("--csv", a->csv, "one row per done job, one column per scalar");
  auto* js = cmd->add_flag("--json", a->as_json,
                           "one object per done job with spec, summary and artifacts");
  csv->excludes(js);
  cmd->add_option("--campaign", a->campaign, "only this campaign");
  cmd->add_option("--out,-o", a->out, "file to write (default: stdout)");
  cmd->callback([a, &ctx] {
    if (!a->csv && !a->as_json)
      throw InputError("command line", "export", "choose --csv or --json");
    if (!fs::exists(ctx.db_path)) throw InputError(ctx.db_path, "", "no such database");
    db::Database database(ctx.db_path, db::Database::Mode::read_only);
    require_campaign(database, a->campaign);
    std::ofstream file;
    if (!a->out.empty()) {
      file.open(a->out);
      if (!file) throw RuntimeError("cannot write " + a->out);
    }
    std::ostream& out = a->out.empty() ? std::cout : file;
    db::Statement s(database, R"sql(
      SELECT r.*, j.reference AS reference FROM results r JOIN jobs j ON j.job_hash = r.job_hash
      WHERE j.state = 'done'
        AND (?1 IS NULL OR r.job_hash IN (SELECT job_hash FROM campaign_jobs WHERE campaign = ?1))
      ORDER BY j.rowid)sql");
    s.bind(1, opt(a->campaign));
    const int n = s.column_count();
    if (a->csv) {
      bool first = true;
      for (int i = 0; i < n; ++i) {
        const auto name = s.column_name(i);
        if (name == "spec" || name == "summary" || name == "reference") continue;
        out << (first ? "" : ",") << name;
        first = false;
      }
      out << '\n';
      while (s.step()) {
        first = true;
        for (int i = 0; i < n; ++i) {
          const auto name = s.column_name(i);
          if (name == "spec" || name == "summary" || name == "reference") continue;
          out << (first ? "" : ",") << csv_cell(cell(s, i));
          first = false;
        }
        out << '\n';
      }
      return;
    }
    json rows = json::array();
    while (s.step()) {
      json row = json::object();
      for (int i = 0; i < n; ++i) {
        const auto name = s.column_name(i);
        if (name == "spec" || name == "summary" || name == "reference") {
          row[name] = s.is_null(i) ? json() : json::parse(s.column_text(i));
        } else {
          row[name] = value_of(s, i);
        }
      }
      json artifacts = json::array();
      for (const auto& art : db::job_artifacts(database, row["job_hash"].get<std::string>())) {
        artifacts.push_back(
            {{"name", art.name}, {"path", art.path}, {"size", art.size}, {"sha256", art.sha256}});
      }
      row["artifacts"] = artifacts;
      rows.push_back(row);
    }
    out << rows.dump(2) << '\n';
  });
}

}  // namespace

void register_queue(CLI::App& app, Context& ctx) {
  register_run(app, ctx);
  register_status(app, ctx);
  register_query(app, ctx);
  register_export(app, ctx);
}

}  // namespace shearlab::cli
