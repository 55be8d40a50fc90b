// What `ballast COMMAND --help` prints: each subcommand's usage, options and defaults, where a user looks.
#include <string_view>

#include "cli/commands.hpp"

namespace ballast::cli {

namespace {

struct HelpText {
  std::string_view command;
  std::string_view text;
};

constexpr HelpText kHelp[] = {
    {"run", R"(usage: ballast run SCENE.json [--out DIR]

Runs a scene file (schemas/scene.schema.json): its rain fill if it has one, then time.duration more.
  --out DIR   result folder (default ./result): DIR/scene.json is a byte copy of the input,
              DIR/result.json the particles, wall forces, kinetic energy, warnings and engine version
Exit codes: 0 done, 2 bad input (the JSON pointer named), 3 the simulation stopped on a guard, 1 other.
)"},
    {"repose", R"(usage: ballast repose CONFIG.json [--out DIR] [--checkpoint-interval S | --no-checkpoint]

The injection angle-of-repose test of the seed paper: rain-fill the cylinder to its rim, strike off, lift it,
let the heap come to rest and measure H and L_i; alpha = arctan(n H / sum L_i) (Eq. 2).
CONFIG.json follows schemas/repose.schema.json; every field is optional (echo '{}' > c.json is the paper's
test: 250 x 900 mm cylinder, 10 mm/s, ballast_blocky clumps, parameters 0.72 / 0.56 / 0.27, cdt rolling with
the contact lever, E = 5.45e8 Pa).
  --out DIR                  result folder (default ./result): config.json, result.json, snapshots/
  --checkpoint-interval S    write DIR/checkpoint.bin every S s of wall time (default 300); a run killed part
                             way and started again with the same config and --out resumes there and gives
                             the same result to the bit; the file goes once the run completes
  --no-checkpoint            write none
Exit codes: 0 done, 2 bad config, 3 the simulation stopped on a guard, 1 other.
)"},
    {"lateral", R"(usage: ballast lateral CONFIG.json [--out DIR] [--measured FILE]
                       [--checkpoint-interval S | --no-checkpoint]

The lateral resistance test of a ballasted bed (seed paper 6.2): rain the bed in between moulds over a rigid
subgrade, level it, lower the sleepers onto it under their weight, rain in the cribs and shoulders and dress
them to the profile, take the moulds off, let the bed come to rest, then push the middle sleeper along its
length at a constant speed while it is free to lift and tilt.
CONFIG.json follows schemas/lateral.schema.json; every field is optional ('{}' is the paper's bed: three
Type-III sleepers at 0.6 m, 0.35 m under them, 0.5 m shoulders 0.15 m high, 1:1.75 slopes, ballast_blocky
clumps with their stones' mass, parameters 0.72 / 0.56 / 0.27, E = 5.45e8 Pa, pushed 10 mm at 1 mm/s; some
10^5 clumps, hours on two cores).
  --out DIR                  result folder (default ./result): config.json, result.json (the curve, the
                             resistance at 1, 2, 5 and 10 mm, the plateau, the share of base, cribs and
                             shoulder, the bed's density), curve.csv, snapshots/ (bed, final)
  --measured FILE            measured rounds (schemas/measured_data.schema.json, tests of kind "lateral":
                             displacement and force, with units) set beside the curve in result.json's
                             `measured`: per round the RMSE over the common displacements and the
                             resistance at 2 mm; read before the run, so a bad file is refused at once
  --checkpoint-interval S    write DIR/checkpoint.bin every S s of wall time (default 300); a run killed part
                             way and started again with the same config and --out resumes there, to the bit
  --no-checkpoint            write none
Exit codes: 0 done, 2 bad config, 3 the simulation stopped on a guard or the bed did not come to rest, 1 other.
)"},
    {"render", R"(usage: ballast render STATE.json [options]

Draws a snapshot (DIR/snapshots/*.json) or a repose result.json with OSMesa.
  --view front|top|iso|EYE:TARGET   default front; EYE:TARGET as x,y,z:x,y,z in metres
  --size WxH                        default 1024x768
  --color size|speed|height|clump   default size
  --cut AXIS:POSITION:THICKNESS     only the slab |AXIS - POSITION| <= THICKNESS/2 (m): the particles whose
                                    centres lie in it and the walls that reach it, as a section drawing
                                    (a bed through its middle sleeper: --cut y:0:0.3, seen --view front)
  --ortho                           parallel projection
  --background RRGGBB               default ffffff
  --no-walls, --no-scale-bar
  -o, --out PNG                     the picture
  --vtu FILE                        the spheres as a ParaView .vtu (give -o, --vtu or both)
)"},
    {"shapes", R"(usage: ballast shapes [--spheres N] [--min-radius-ratio R] [--stl FILE --scale S]

Fills the built-in stones (or an STL stone) with spheres and prints how well each clump fits its stone.
  --spheres N            spheres per clump, 1..10000 (default 20)
  --min-radius-ratio R   smallest sphere / largest, within 0..1
  --stl FILE             a closed stone mesh in metres; --scale S multiplies it
)"},
    {"design",
     R"(usage: ballast design bbd|ccd|factorial --factors LETTER:LOW:HIGH[:NAME[:UNIT]],... [options]

Writes a designed experiment's runs as CSV (run,std_order,point_type,A,B,...) or JSON.
  --center N            centre points (default 3; 0 for factorial)
  --ccd circumscribed|inscribed|face-centred, --alpha rotatable|A   (ccd)
  --levels 2|3          (factorial)
  --randomize SEED      run order from a portable seeded stream
  --format csv|json     default csv
)"},
    {"fit", R"(usage: ballast fit DATA.csv --response Y [options]

Response-surface fit by least squares with ANOVA, lack of fit and fit statistics (FIT.json).
  --factors LETTER:LOW:HIGH,...   the coding limits (default: the data's range)
  --model TERMS                   e.g. 1,A,B,AB,A2 (or --select)
  --select backward               term selection; with --alpha (default 0.1),
                                  --candidates quadratic|cubic|quartic (default quadratic), --hierarchy on|off (on)
  --coding coded|actual           default coded
  --ss partial|sequential         Type III (default) or Type I sums of squares
  --out FIT.json, --table         write the fit; print the ANOVA table
)"},
    {"optimize", R"(usage: ballast optimize FIT.json --target T [--tolerance D] [options]

Settings inside the limits whose prediction is the target: the one nearest the design centre (coded), a
sample of the solution set and the intervals at each.
  --tolerance D       half-width of the accepted band (default 0)
  --fix A=V,...       hold factors; --from A=V,... start point; --check A=V,... judge given settings
  --samples N         contour samples (default 24)
  --confidence C      of the intervals (default 0.95)
)"},
    {"surface", R"(usage: ballast surface FIT.json --x B --y C [--at A=V,...] [--points N]

Predictions of a fit on a grid over two factors (the others at --at, default the centre).
  --points N (or --x-points, --y-points)   grid size per axis (default 21)
)"},
    {"desirability", R"(usage: ballast desirability --goal FIT.json=GOAL [--goal ...]

Several responses at once (Derringer-Suich). GOAL: target:LOW:T:HIGH, max:LOW:HIGH or min:LOW:HIGH.
)"},
    {"ttest",
     R"(usage: ballast ttest --sample X,X,... (--mu M | --against Y,Y,... | --against-lab LAB.json) [options]

One-sample, Welch (default for two samples), --pooled or --paired t tests, with the interval of the
difference; --margin D adds the equivalence test (TOST) with margin D.
  --alpha A (TOST level, default 0.05), --confidence C (default 0.95)
)"},
    {"lab", R"(usage: ballast lab repose DATA.json

The laboratory angle of repose from raw H and L_i (schemas/lab_repose.schema.json, units explicit): each
test's angle (Eq. 2), the mean, sd, se and relative error (Eqs. 3-7).
)"},
    {"loop", R"(usage: ballast loop DATA.json [--model MODEL | --calibration DIR] [--seeds N] [--first-seed S]
                   [--jobs N] [--alpha A] [--json OUT.json]

Checks a model against measured data it was not fitted to. DATA.json is a measured data set
(schemas/measured_data.schema.json; a `ballast lab repose` file is one of a single condition): tests with the
conditions the laboratory declares and their H and L_i, or lateral rounds of force against displacement.
Each condition is run under the model with N seeds (the same seeds in every condition); per condition and
observable (angle, H, mean L; for rounds the resistance at 2 mm and the plateau, read from the measured and
the simulated curves alike) the residual measured - predicted and its standard error from the laboratory's replicate scatter and the model's seed scatter
(Welch); then a family of tests, Holm-adjusted: a bias per observable, a trend against each config field that
varies across the conditions, and a scatter of the residuals beyond their noise; each with the smallest
effect these data detect (alpha over the family, power 0.8).
  --model MODEL       a repose config (for rounds a lateral config; file or inline JSON) with the model's own
                      fields, such as {"parameters": {"restitution": 0.72, "static_friction": 0.56,
                      "rolling_friction": 0.27}}; the conditions' declared fields are merged over it (default:
                      the schema's defaults)
  --seeds N           model runs per condition (default 6, at least 2)
  --first-seed S      the seeds are S .. S+N-1 (default 1)
  --jobs N            runs at once, one engine thread each (default: the cores)
  --alpha A           family-wise level (default 0.05)
  --knob SPEC         a candidate of your own: POINTER=LOW:HIGH[:DECLARED], or POINTER*=LOW:HIGH for a factor
                      on the declared value ("/cylinder/static_friction=0:0.6:0"), or NAME={PATCH} for a
                      discrete alternative, a JSON merge patch over each condition
                      ('jack={"push":{"control":"force","load_steps":[20,40,60],"step_hold":0.1}}')
  --free SPEC         one of the model's own (calibrated) parameters, free to move with every candidate so
                      that a bias the calibration absorbed is not named as an effect, such as
                      /parameters/rolling_friction=0:0.4:0.27 (same syntax; give :DECLARED, the model's
                      value, unless MODEL sets the field)
  --calibration DIR   the model of a finished calibration that scripts/export-job copied to DIR (job.json,
                      surface.json), as a loop job's "calibration_job" takes it: its optimum's parameters and
                      repose config, each of its factors free within its limits (after your own --free), and
                      with its fitted surface they move only along its solution set (instead of --model)
  --no-catalogue      only the --knob candidates (default: also the floor friction, tube wall friction,
                      floor restitution and lift speed factor; for rounds the sleeper friction, the bed's
                      compaction, the push speed factor and jack loading: load steps of an eighth of the
                      rounds' mean plateau, each held an eighth of the declared push's duration, where the
                      rounds declare a constant speed)
  --model-candidates  also what the model may lack: the stones' shape (clumps where MODEL has spheres), the
                      rolling torque's other lever, and Young's modulus as a factor 0.5-2
  --json OUT.json     the whole report: conditions, residuals, tests, candidates, the effect added, cost
Then the candidates: each knob run at two more values in every condition (the same seeds); a score test of
the residuals of H and mean L (of the 2 mm reading and the plateau) of all conditions along the knob's sensitivity (Holm over the candidates)
says which show an effect, and the one whose fit within its range explains most is named, with its value,
interval and held-out error; else none is detectable, with the change each knob would need to be. A named
effect is run again with fresh seeds: the residuals before and after. A discrete alternative is run beside
the declared protocol, both with fresh seeds; the fit is the weight of its effect (0 to 1, one-sided), and
it is named only where its interval reaches 1, since it is added whole.
Cost: conditions x seeds x (2 x knobs + 2) runs.
)"},
    {"synth", R"(usage: ballast synth --out DATA.json [--test repose|lateral] [--declared J] [--condition J]..
                    [--actual J] [--model J] [--replicates N] [--first-seed S] [--units cm] [--round R]
                    [--force-units N] [--read-every D] [--jobs N]

Makes a measured data set with the engine, as a laboratory would measure it: each condition run with
N independent fills (heaps, or lateral beds pushed), H and L_i rounded to R units, or a round's force read
every D units of displacement and rounded to R force units. J is a repose config, or with --test lateral a
lateral config (file or inline JSON):
  --declared J     the conditions common to all tests, written to the set as declared (default {})
  --condition J    one condition's fields over --declared (repeat for several; default one condition)
  --actual J       fields set in the runs but not declared: the undeclared effect, such as
                   {"floor": {"static_friction": 0.25}}; recorded under "synthetic", which the loop never reads
  --model J        the material's own fields (contact parameters, shape), not written as declared
  --replicates N   tests per condition (default 5)
  --first-seed S   the fills' seeds are S, S+1, ... (default 1001, apart from the loop's 1..N)
  --units U        m, cm or mm (default cm; mm for lateral rounds);  --round R: readings to R units
                   (default 0.5; 0: none)
  --test T         repose (default) or lateral: rounds of the middle sleeper's force against displacement
  --force-units F  lateral: N (default) or kN;  --read-every D: a reading every D units (default 0.5)
)"},
    {"serve", R"(usage: ballast serve [options]

The job service: a REST API under /api/v1 and the web page at /.
  --db FILE              SQLite store (default ballast.db)
  --data DIR             run folders DIR/runs/ID/ and STL stones DIR/stl/ (default ballast-data)
  --host ADDRESS         default 127.0.0.1
  --port N               default 8080 (0: any free port, printed at start)
  --workers N            runs at once (default 2)
  --threads-per-run N    engine threads per run (default: the usable cores divided among the workers)
  --max-queued-jobs N    jobs queued or running at most; POST /jobs answers 429 beyond (default 100)
  --worker-nice N        nice value of the DEM threads (0-19, default 10), so requests are answered first
  --checkpoint-interval S  s of wall time between a run's checkpoints in DIR/runs/ID/checkpoint.bin (default
                         300; -1 none): a run cut off by a stop, a crash or a lost machine resumes there
                         when the service starts again, and gives the result it would have given
  --web DIR              the page's folder (default the source tree's web/)
  --token-file FILE      writes (POST) need 'Authorization: Bearer TOKEN', TOKEN the file's first line (at
                         least 16 characters); required with a --host other than loopback. Put TLS in
                         front (a reverse proxy) when the service leaves the machine: the token travels
                         in clear over HTTP
  --token-reads          the API's reads need the token too (the page asks for it once)
  --read-only            only read the database (an archive, a copy on a read-only share): no worker runs,
                         and submit and cancel answer 503 with the reason. A database whose file or file
                         system cannot be written is served so without this option

Runs on a Slurm cluster (README, "On a cluster"): DIR must be on a file system the compute nodes share, at
the same path, and the nodes must run this same ballast binary at the same path; the database stays here.
  --executor local|slurm each stage's runs go out as one sbatch job array instead of to worker threads
                         (default local); --workers N is then the array's limit of tasks at once, and
                         --threads-per-run N each task's --cpus-per-task and engine threads (default 1)
  --slurm-partition P    sbatch --partition (default the cluster's)
  --slurm-time LIMIT     sbatch --time (default the partition's); a task that hits it resumes from its
                         last checkpoint, or fails at once when it wrote none
  --slurm-runs-per-task N  runs one task makes in turn (default 1): several short runs share a dispatch
  --slurm-max-failures N task ends without a result (failed, node lost, killed) before the run is recorded
                         as failed (default 3)
  --sbatch-option OPT    a further sbatch option, --NAME=VALUE (repeatable: --account, --qos, --mem, ...)
  --slurm-poll S         s between looks at squeue and the run folders (default 1)
)"},
    {"task", R"(usage: ballast task --data DIR --runs-file FILE [--index N] [--threads N] [--checkpoint-interval S]

One array task of `ballast serve --executor slurm`, as the batch script the service writes in
DIR/slurm/BATCH/task.sh starts it: the runs on line N+1 of FILE (N: --index, else $SLURM_ARRAY_TASK_ID),
each made from DIR/runs/ID/input.json into DIR/runs/ID/ exactly as a worker thread of the service makes it,
with its progress in progress.json and its outcome in outcome.json, which the service records. A run that
already has an outcome is skipped. SIGTERM (scancel, the time limit) stops the run under way within a step;
its checkpoint (every --checkpoint-interval s of wall time, default 300) stays for the next attempt.
  --threads N            engine threads (default 1)
)"},
    {"submit", R"(usage: ballast submit REQUEST.json [--wait] [--server URL] [--poll SECONDS]

Submits a job (schemas/job_request.schema.json) and prints its id; --wait follows its progress to the end.
  --server URL       default $BALLAST_SERVER or http://127.0.0.1:8080
  --poll SECONDS     default 1
  --token-file FILE  the server's token (serve --token-file), default $BALLAST_TOKEN_FILE
)"},
    {"status", R"(usage: ballast status ID [--server URL]

Prints a job of the service (state, progress, result).
  --server URL       default $BALLAST_SERVER or http://127.0.0.1:8080
  --token-file FILE  the server's token, for a server whose reads need it; default $BALLAST_TOKEN_FILE
)"},
    {"restore", R"(usage: ballast restore EXPORT_DIR [--db FILE] [--data DIR]

Puts a job that scripts/export-job copied out of another service (EXPORT_DIR/job.json, runs.json,
surface.json, checkpoints/run-ID.bin.gz) back into a database, with its job and run ids: its finished runs
as they were, its unfinished runs queued, each with its checkpoint when the export has one. Then
`ballast serve --db FILE --data DIR` goes on with the job where the other machine stopped. Serve it with a
build of the job's engine version (printed when this build differs), so that its runs do not mix engines.
  --db FILE    the database to restore into (default ballast.db; created if missing); the job's and its
               runs' ids must be free in it
  --data DIR   the service's data folder, where checkpoints go (default ballast-data)
)"},
    {"version", R"(usage: ballast version

Prints the engine version and the commit it was built from (0.1.0+COMMIT, -dirty for uncommitted changes).
)"},
};

}  // namespace

std::string_view command_help(std::string_view command) {
  for (const HelpText& help : kHelp) {
    if (help.command == command) return help.text;
  }
  return {};
}

}  // namespace ballast::cli
