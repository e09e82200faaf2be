"""The run history (issue 14): an SQLite database of bench results, one row
per run (instance x variant) of every results directory added, with the commit,
date and machine of the results set it came from.

    bguard history add RESULTS_DIR... --db HISTORY.sqlite
    bguard history list --db HISTORY.sqlite
    bguard history upgrade --db HISTORY.sqlite

Schema (docs/formats.md, "bguard history"): `schema_version` (one row per
migration applied), `result_sets` (one row per results directory: commit, date,
machine context), `runs` (one row per bench row), and the view `runs_view`
(runs joined with their result set) that pandas reads with
`pd.read_sql("SELECT * FROM runs_view", con)`.

Why SQLite through Python's sqlite3 module: a single file, transactions (a
failed `add` leaves the history as it was), concurrent readers, and pandas
reads it without any other client.

Exit codes (docs/cli.md): 0 ok, 2 usage, 3 invalid input (not a results
directory, a row of an unknown format version, a file that is not a bguard
history, a history of a newer schema), 5 I/O error (cannot create or write the
database), 6 internal error.
"""
import argparse
import datetime
import hashlib
import json
import os
import sqlite3
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_io import upgrade_row  # noqa: E402

EXIT_OK, EXIT_USAGE, EXIT_INPUT, EXIT_IO, EXIT_INTERNAL = 0, 2, 3, 5, 6

# PRAGMA application_id of a bguard history ("BGHS"): tells a bguard history
# from any other SQLite file before a single table is read.
APPLICATION_ID = 0x42474853
SCHEMA_VERSION = 1
ROW_VERSIONS = (1, 2)  # bguard-run versions this reader knows (harness/README.md)

MS_KEYS = ["read", "input_checks", "step1", "step2", "step3", "step4", "step5", "pipeline", "verify", "write",
           "total"]
COUNT_KEYS = ["input_curves", "degree", "bisections_step1", "bisections_step2", "pieces_after_step1", "pieces",
              "max_depth", "envelope_tests", "curved_elements", "straight_elements", "elements", "split_triangles",
              "vertices"]

SET_COLUMNS = [  # (name, SQL type): result_sets, after set_id
    ("identity", "TEXT NOT NULL UNIQUE"), ("git_commit", "TEXT NOT NULL"), ("build_commit", "TEXT"),
    ("source_dirty", "INTEGER"), ("date", "TEXT NOT NULL"), ("host", "TEXT"), ("os", "TEXT"), ("cpu", "TEXT"),
    ("cpus", "INTEGER"), ("build_type", "TEXT"), ("compiler", "TEXT"), ("command_line", "TEXT"),
    ("shards", "INTEGER NOT NULL"), ("wall_s", "REAL"), ("results_dir", "TEXT"), ("added_utc", "TEXT NOT NULL"),
    ("context_json", "TEXT NOT NULL")]
RUN_COLUMNS = (
    [("key", "TEXT NOT NULL"), ("dataset", "TEXT NOT NULL"), ("instance", "TEXT NOT NULL"), ("file", "TEXT"),
     ("variant", "TEXT NOT NULL"), ("construction", "TEXT"), ("construction_used", "TEXT"), ("backend", "TEXT"),
     ("o_point", "TEXT"), ("mu", "TEXT NOT NULL"), ("row_version", "INTEGER NOT NULL"),
     ("outcome", "TEXT NOT NULL"), ("failure_kind", "TEXT"), ("failed_step", "TEXT"),
     ("failed_step_number", "INTEGER"), ("reason", "TEXT"), ("domain", "TEXT"), ("verdict", "TEXT NOT NULL"),
     ("conformance_mode", "TEXT")]
    + [("ms_" + k, "REAL") for k in MS_KEYS]
    + [("worker_wall_ms", "REAL"), ("max_rss_mb", "REAL"), ("worker_exit_code", "INTEGER"),
       ("worker_signal", "INTEGER")]
    + [(k, "INTEGER") for k in COUNT_KEYS]
    + [("min_det_lower_bound", "REAL"), ("regular", "INTEGER"), ("irregular", "INTEGER"), ("undecided", "INTEGER"),
       ("degenerate_in_double", "INTEGER"), ("sj_min", "REAL"), ("sj_p01", "REAL"), ("sj_median", "REAL"),
       ("sj_mean", "REAL"), ("econf_median", "REAL"), ("econf_mean", "REAL"), ("econf_max", "REAL"),
       ("hw_max", "REAL"), ("hw_mean", "REAL"), ("hw_count", "INTEGER")])

_SET_VIEW = ["git_commit", "build_commit", "source_dirty", "date", "host", "os", "cpu", "cpus", "build_type",
             "compiler", "shards"]

# Migrations: MIGRATIONS[v] takes a history of schema v-1 to schema v (0 = an
# empty file). Rule: an applied migration is never edited; a new schema
# version appends a step here (ALTER TABLE ... ADD COLUMN with a default,
# new tables, a re-created view) and bumps SCHEMA_VERSION. `history add` and
# `history upgrade` apply the missing steps in order in one transaction.
MIGRATIONS = {
    1: ["CREATE TABLE schema_version (version INTEGER PRIMARY KEY, applied_utc TEXT NOT NULL, note TEXT NOT NULL)",
        "CREATE TABLE result_sets (set_id INTEGER PRIMARY KEY, "
        + ", ".join(f"{n} {t}" for n, t in SET_COLUMNS) + ")",
        "CREATE TABLE runs (run_id INTEGER PRIMARY KEY, "
        "set_id INTEGER NOT NULL REFERENCES result_sets(set_id), "
        + ", ".join(f"{n} {t}" for n, t in RUN_COLUMNS) + ", UNIQUE (set_id, key))",
        "CREATE INDEX runs_by_group ON runs (dataset, variant, mu)",
        "CREATE VIEW runs_view AS SELECT r.run_id, r.set_id, "
        + ", ".join("s." + c for c in _SET_VIEW) + ", "
        + ", ".join("r." + n for n, _ in RUN_COLUMNS)
        + " FROM runs r JOIN result_sets s USING (set_id)"],
}
MIGRATION_NOTES = {1: "bguard history schema 1: result_sets, runs, runs_view"}


class HistoryError(Exception):
    """A refusal with its exit code and a message naming the file and reason."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


def _utc_now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


# ---------------------------------------------------------------- the database

def _tables(con):
    return sorted(r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type IN ('table', 'view')"))


def schema_of(con, path):
    """The schema version of an open history, 0 for an empty database; raises
    HistoryError(3) for a file that is not SQLite or not a bguard history."""
    try:
        app = con.execute("PRAGMA application_id").fetchone()[0]
        tables = _tables(con)
    except sqlite3.DatabaseError as e:
        raise HistoryError(EXIT_INPUT, f"{path}: not an SQLite database ({e})")
    if not tables and app == 0:
        return 0
    if app != APPLICATION_ID or "schema_version" not in tables:
        raise HistoryError(EXIT_INPUT, f"{path}: an SQLite database but not a bguard history "
                                       f"(application_id {app:#x}, tables: {', '.join(tables) or 'none'})")
    try:
        v = con.execute("SELECT MAX(version) FROM schema_version").fetchone()[0]
    except sqlite3.DatabaseError as e:
        raise HistoryError(EXIT_INPUT, f"{path}: damaged bguard history: {e}")
    if not isinstance(v, int) or v < 1:
        raise HistoryError(EXIT_INPUT, f"{path}: damaged bguard history: no schema version recorded")
    if v > SCHEMA_VERSION:
        raise HistoryError(EXIT_INPUT, f"{path}: a history of schema {v}, written by a newer bguard "
                                       f"(this one reads schemas up to {SCHEMA_VERSION})")
    return v


def open_history(path, write=True):
    """An sqlite3 connection in autocommit mode (transactions are explicit) to
    a history at the current schema. write=True creates the file and applies
    missing migrations (one transaction); write=False opens it read-only and
    refuses a missing file or an older schema."""
    if not write and not os.path.exists(path):
        raise HistoryError(EXIT_IO, f"{path}: no such history database")
    if os.path.isdir(path):
        raise HistoryError(EXIT_IO, f"{path}: is a directory, not a history database")
    try:
        if write:
            con = sqlite3.connect(path, isolation_level=None, timeout=60)
        else:
            con = sqlite3.connect("file:" + _uri_path(path) + "?mode=ro", uri=True, isolation_level=None, timeout=60)
    except sqlite3.Error as e:
        raise HistoryError(EXIT_IO, f"{path}: cannot open ({e})")
    try:
        v = schema_of(con, path)
        if v == SCHEMA_VERSION:
            return con
        if not write:
            raise HistoryError(EXIT_INPUT, f"{path}: a history of schema {v}; `bguard history upgrade --db {path}` "
                                           f"brings it to schema {SCHEMA_VERSION}")
        migrate(con, path)
        return con
    except BaseException:
        con.close()
        raise


def _uri_path(path):
    return os.path.abspath(path).replace("%", "%25").replace("?", "%3f").replace("#", "%23")


def migrate(con, path):
    """Applies MIGRATIONS[v+1 .. SCHEMA_VERSION] in one transaction."""
    try:
        con.execute("BEGIN IMMEDIATE")
        v = schema_of(con, path)  # again, under the write lock: another writer may have migrated
        for step in range(v + 1, SCHEMA_VERSION + 1):
            for sql in MIGRATIONS[step]:
                con.execute(sql)
            con.execute("INSERT INTO schema_version (version, applied_utc, note) VALUES (?, ?, ?)",
                        (step, _utc_now(), MIGRATION_NOTES.get(step, "")))
        con.execute(f"PRAGMA application_id = {APPLICATION_ID}")
        con.execute("COMMIT")
    except sqlite3.Error as e:
        if con.in_transaction:
            con.execute("ROLLBACK")
        raise HistoryError(_sqlite_exit(e), f"{path}: cannot create or upgrade the history ({e})")


def _sqlite_exit(e):
    """I/O for what the file system refused, invalid input for a damaged file."""
    text = str(e).lower()
    if isinstance(e, sqlite3.DatabaseError) and ("not a database" in text or "malformed" in text):
        return EXIT_INPUT
    return EXIT_IO


# ----------------------------------------------------------- a results directory

def result_set_identity(ctx, first_row=None):
    """What makes two results directories the same results: the first driver
    session's header (commit, host, date, command line; harness/context.cpp
    keeps it through resumes) and the first row written (a resume appends
    after it; its timings tell apart two runs whose headers coincide), or for
    a merge the headers of its parts. A directory added again, resumed or
    copied elsewhere has the same identity."""
    if isinstance(ctx.get("merged_from"), list) and ctx["merged_from"]:
        parts = sorted(result_set_identity(c) for c in ctx["merged_from"] if isinstance(c, dict))
        basis = ["merge"] + parts
    else:
        basis = [ctx.get(k) for k in ("commit", "source_commit", "host", "date", "command_line")]
        if first_row is not None:
            basis.append(first_row)
    return hashlib.sha256(json.dumps(basis, sort_keys=True).encode()).hexdigest()


def _wall_s(ctx):
    if isinstance(ctx.get("merged_from"), list):
        vals = [_wall_s(c) for c in ctx["merged_from"] if isinstance(c, dict)]
        vals = [v for v in vals if v is not None]
        return sum(vals) if vals else None
    vals = [s.get("wall_s") for s in ctx.get("sessions", []) if isinstance(s, dict)
            and isinstance(s.get("wall_s"), (int, float))]
    return float(sum(vals)) if vals else None


def read_results_dir(d):
    """(result_set dict, list of run dicts) of a results directory; raises
    HistoryError(3) naming the file (and line) for anything it cannot take."""
    runs_path, ctx_path = os.path.join(d, "runs.jsonl"), os.path.join(d, "context.json")
    if not os.path.isdir(d) or not os.path.isfile(runs_path):
        raise HistoryError(EXIT_INPUT, f"{d}: not a results directory (no runs.jsonl; `bguard bench run` writes one)")
    if not os.path.isfile(ctx_path):
        raise HistoryError(EXIT_INPUT, f"{ctx_path}: missing: without it the commit and date of these results "
                                       f"are unknown")
    try:
        with open(ctx_path) as f:
            ctx = json.load(f)
    except (OSError, ValueError) as e:
        raise HistoryError(EXIT_INPUT, f"{ctx_path}: not a JSON object ({e})")
    if not isinstance(ctx, dict):
        raise HistoryError(EXIT_INPUT, f"{ctx_path}: not a JSON object")
    commit = ctx.get("source_commit") or ctx.get("commit")
    if not isinstance(commit, str) or not commit or commit == "unknown":
        raise HistoryError(EXIT_INPUT, f"{ctx_path}: no commit (keys 'source_commit' / 'commit')")
    date = ctx.get("date")
    if not isinstance(date, str) or len(date) < 10:
        raise HistoryError(EXIT_INPUT, f"{ctx_path}: no date (key 'date', UTC ISO 8601)")
    dirty = ctx.get("source_dirty")
    rs = {"identity": None, "git_commit": commit,
          "build_commit": ctx.get("commit") if isinstance(ctx.get("commit"), str) else None,
          "source_dirty": None if dirty is None else int(bool(dirty)), "date": date,
          "host": ctx.get("host"), "os": ctx.get("os"), "cpu": ctx.get("cpu"),
          "cpus": ctx.get("cpus") if isinstance(ctx.get("cpus"), int) else None,
          "build_type": ctx.get("build_type"), "compiler": ctx.get("compiler"),
          "command_line": ctx.get("command_line"),
          "shards": len(ctx["merged_from"]) if isinstance(ctx.get("merged_from"), list) else 1,
          "wall_s": _wall_s(ctx), "results_dir": os.path.abspath(d), "added_utc": _utc_now(),
          "context_json": json.dumps(ctx, sort_keys=True)}
    try:
        with open(runs_path, "rb") as f:
            lines = f.read().split(b"\n")
    except OSError as e:
        raise HistoryError(EXIT_IO, f"{runs_path}: cannot read ({e})")
    # The writer appends one line per row; a kill can leave a torn last line
    # (no newline yet). That one is skipped; any other bad line is damage.
    runs, seen, first_row = [], set(), None
    last = len(lines) - 1
    for n, raw in enumerate(lines, start=1):
        if not raw.strip():
            continue
        try:
            r = json.loads(raw)
        except ValueError as e:
            if n - 1 == last:
                print(f"bguard history: {runs_path}:{n}: torn last line skipped", file=sys.stderr)
                continue
            raise HistoryError(EXIT_INPUT, f"{runs_path}:{n}: not a JSON row ({e})")
        runs.append(flatten_row(r, f"{runs_path}:{n}"))
        if first_row is None:
            first_row = r
        if runs[-1]["key"] in seen:
            raise HistoryError(EXIT_INPUT, f"{runs_path}:{n}: key {runs[-1]['key']} repeated")
        seen.add(runs[-1]["key"])
    rs["identity"] = result_set_identity(ctx, first_row)
    return rs, runs


def _num(v):
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _int(v):
    return int(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and float(v).is_integer() else None


def _text(v):
    return v if isinstance(v, str) else None


def flatten_row(r, where):
    """One bguard-run row (v1 upgraded as the harness does) as a runs record."""
    if not isinstance(r, dict) or r.get("format") != "bguard-run":
        raise HistoryError(EXIT_INPUT, f"{where}: not a bguard-run row (format {r.get('format')!r})"
                           if isinstance(r, dict) else f"{where}: not a bguard-run row (a JSON {type(r).__name__})")
    version = r.get("version")
    if version not in ROW_VERSIONS:
        newer = isinstance(version, int) and version > max(ROW_VERSIONS)
        raise HistoryError(EXIT_INPUT, f"{where}: bguard-run version {version!r}"
                           + (", written by a newer bguard" if newer else "")
                           + f" (this history reads versions {', '.join(map(str, ROW_VERSIONS))})")
    r = upgrade_row(r)
    for k in ("key", "dataset", "instance", "variant", "mu"):
        if not isinstance(r.get(k), str) or not r[k]:
            raise HistoryError(EXIT_INPUT, f"{where}: bguard-run row without '{k}'")
    if r.get("outcome") not in ("success", "failure"):
        raise HistoryError(EXIT_INPUT, f"{where}: outcome {r.get('outcome')!r} is neither success nor failure")
    ms = r.get("ms") if isinstance(r.get("ms"), dict) else {}
    counts = r.get("counts") if isinstance(r.get("counts"), dict) else {}
    v = r.get("verify") if isinstance(r.get("verify"), dict) else {}
    fail = r.get("failure") if isinstance(r.get("failure"), dict) else {}
    worker = r.get("worker") if isinstance(r.get("worker"), dict) else {}
    sj = v.get("scaled_jacobian") if isinstance(v.get("scaled_jacobian"), dict) else {}
    ec = v.get("e_conf") if isinstance(v.get("e_conf"), dict) else {}
    hw = r.get("element_height_over_width") if isinstance(r.get("element_height_over_width"), dict) else {}
    out = {"key": r["key"], "dataset": r["dataset"], "instance": r["instance"], "file": _text(r.get("file")),
           "variant": r["variant"], "construction": _text(r.get("construction")),
           "construction_used": _text(r.get("construction_used")), "backend": _text(r.get("backend")),
           "o_point": _text(r.get("o_point")) or "midpoint", "mu": r["mu"], "row_version": version,
           "outcome": r["outcome"], "failure_kind": _text(fail.get("kind")),
           "failed_step": None if fail.get("step") is None else str(fail.get("step")),
           "failed_step_number": _int(fail.get("step_number")), "reason": _text(fail.get("reason")),
           "domain": _text(r.get("domain")), "verdict": _text(v.get("verdict")) or "not_run",
           "conformance_mode": _text(v.get("conformance_mode")),
           "worker_wall_ms": _num(worker.get("wall_ms")), "max_rss_mb": _num(worker.get("max_rss_mb")),
           "worker_exit_code": _int(worker.get("exit_code")), "worker_signal": _int(worker.get("signal")),
           "min_det_lower_bound": _num(v.get("min_det_lower_bound")), "regular": _int(v.get("regular")),
           "irregular": _int(v.get("irregular")), "undecided": _int(v.get("undecided")),
           "degenerate_in_double": _int(v.get("degenerate_in_double")), "sj_min": _num(sj.get("min")),
           "sj_p01": _num(sj.get("p01")), "sj_median": _num(sj.get("median")), "sj_mean": _num(sj.get("mean")),
           "econf_median": _num(ec.get("median")), "econf_mean": _num(ec.get("mean")),
           "econf_max": _num(ec.get("max")), "hw_max": _num(hw.get("max")), "hw_mean": _num(hw.get("mean")),
           "hw_count": _int(hw.get("count"))}
    for k in MS_KEYS:
        out["ms_" + k] = _num(ms.get(k))
    for k in COUNT_KEYS:
        out[k] = _int(counts.get(k))
    return out


# ------------------------------------------------------------------- add, list

def add(db, dirs):
    """Adds the results directories to the history in one transaction; returns
    [(dir, rows added, rows already present)]. Every directory is read and
    checked before the first write, so a bad one adds nothing at all."""
    loaded = [(d,) + read_results_dir(d) for d in dirs]
    con = open_history(db, write=True)
    report = []
    try:
        con.execute("BEGIN IMMEDIATE")
        for d, rs, runs in loaded:
            if not runs:  # no results set without runs: its identity is not settled until a first row exists
                report.append((d, 0, 0))
                continue
            row = con.execute("SELECT set_id FROM result_sets WHERE identity = ?", (rs["identity"],)).fetchone()
            if row is None:
                cols = [n for n, _ in SET_COLUMNS]
                cur = con.execute(f"INSERT INTO result_sets ({', '.join(cols)}) VALUES "
                                  f"({', '.join('?' * len(cols))})", [rs[c] for c in cols])
                set_id = cur.lastrowid
            else:
                set_id = row[0]
            cols = ["set_id"] + [n for n, _ in RUN_COLUMNS]
            before = con.total_changes
            con.executemany(f"INSERT OR IGNORE INTO runs ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})",
                            [[set_id] + [r[c] for c in cols[1:]] for r in runs])
            added = con.total_changes - before
            report.append((d, added, len(runs) - added))
        con.execute("COMMIT")
    except sqlite3.Error as e:
        if con.in_transaction:
            con.execute("ROLLBACK")
        raise HistoryError(_sqlite_exit(e), f"{db}: cannot write the history, nothing added ({e})")
    except BaseException:
        if con.in_transaction:
            con.execute("ROLLBACK")
        raise
    finally:
        con.close()
    return report


def list_sets(db):
    con = open_history(db, write=False)
    try:
        return con.execute("SELECT s.set_id, s.git_commit, s.date, s.host, s.shards, COUNT(r.run_id), "
                           "SUM(r.outcome = 'success'), "
                           "SUM(r.verdict IN ('certified', 'certified_rounded')) "
                           "FROM result_sets s LEFT JOIN runs r USING (set_id) "
                           "GROUP BY s.set_id ORDER BY s.date, s.set_id").fetchall()
    finally:
        con.close()


def main(argv=None):
    p = argparse.ArgumentParser(prog="bguard history", description="The run history (SQLite).")
    sub = p.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("add", help="add results directories (idempotent)")
    a.add_argument("dirs", nargs="+", metavar="RESULTS_DIR")
    a.add_argument("--db", required=True, metavar="HISTORY.sqlite")
    ls = sub.add_parser("list", help="one line per results set")
    ls.add_argument("--db", required=True, metavar="HISTORY.sqlite")
    up = sub.add_parser("upgrade", help="apply the schema migrations a history lacks")
    up.add_argument("--db", required=True, metavar="HISTORY.sqlite")
    args = p.parse_args(argv)
    try:
        if args.cmd == "add":
            for d, added, present in add(args.db, args.dirs):
                print(f"bguard history: {d}: {added} rows added, {present} already present -> {args.db}")
        elif args.cmd == "list":
            print("set  commit        date                  host                 shards  runs  success  certified")
            for sid, commit, date, host, shards, n, ok, cert in list_sets(args.db):
                print(f"{sid:<4} {commit:<13} {date:<21} {str(host)[:20]:<20} {shards:>6} {n:>5} {ok or 0:>8} "
                      f"{cert or 0:>10}")
        else:
            open_history(args.db, write=True).close()
            print(f"bguard history: {args.db}: schema {SCHEMA_VERSION}")
    except HistoryError as e:
        print(f"bguard history: {e}", file=sys.stderr)
        return e.code
    except Exception:  # a bug: exit 6 (not 1, which other commands give a meaning)
        traceback.print_exc()
        print("bguard history: internal error (please report it with the command line)", file=sys.stderr)
        return EXIT_INTERNAL
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
