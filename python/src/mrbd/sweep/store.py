"""Results on disk: one Parquet part file per batch of finished cases.

Layout of a sweep's output folder:
  results/part-<UTC time>-<pid>-<seq>.parquet   one row per case (written atomically:
                                                 to a hidden temporary file, then renamed)
  plots/*.png                                    the study's figures
  study.toml                                     a copy of the study file of the last run
  summary.json                                   counts and timings of the last run

A case's row is never rewritten: --resume skips every case whose id already
has a row. When a case does have several rows (only after --retry-failed),
the newest part wins when reading.

Columns: case_id, variant, one per study parameter (names as in the study
file, null where a case does not set it, e.g. current for the bolted
variant), f_road_hz (speed / road.wavelength, Hz), start_values (JSON of what
was set in the FMU), status ('ok' or 'failed'), error (the FMU's error
messages, or the exception), fmu_log (everything the FMU logged), one float
column per metric (unit and description in the field metadata), one integer column
per validity monitor (validity.tyreLiftOff, validity.suspensionTravel,
validity.mreDeflection, validity.mreRate: the FMU's episode counts at the end;
null for a failed case or an FMU without the count), ts:time and
ts:<output> list columns for kept outputs, fmu_sha256, and the provenance
columns run_worker (Dask worker address or 'serial'), run_wall_s, run_cpu_s (the
case's CPU time on its thread) and run_fmu_cpu_s (of that, inside the FMU's
stepping loop; null for runner fmpy). Parts written before the last two
existed read back with nulls there.
"""

import os
import sys
import time
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from . import FORMAT_VERSION
from .metrics import METRICS, VALIDITY

#: Columns that describe where and how fast a case ran, not what it computed.
PROVENANCE_COLUMNS = ("run_worker", "run_wall_s", "run_cpu_s", "run_fmu_cpu_s")


def _param_type(values):
    vals = [v for v in values if v is not None]
    if vals and all(isinstance(v, bool) for v in vals):
        return pa.bool_()
    if vals and all(isinstance(v, int) and not isinstance(v, bool) for v in vals):
        return pa.int64()
    if vals and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return pa.float64()
    return pa.string()


def schema_for(study, cases) -> pa.Schema:
    """The Parquet schema of a study's rows (the same for every part)."""
    fields = [pa.field("case_id", pa.string(), nullable=False), pa.field("variant", pa.string())]
    for name in study.parameter_names():
        fields.append(
            pa.field(name, _param_type([c.params.get(name) for c in cases]), metadata={"role": "parameter"})
        )
    fields += [
        pa.field(
            "f_road_hz",
            pa.float64(),
            metadata={
                "unit": "Hz",
                "description": "excitation frequency of the sine road, speed / road.wavelength",
            },
        ),
        pa.field("start_values", pa.string()),
        pa.field("status", pa.string()),
        pa.field("error", pa.string()),
        pa.field("fmu_log", pa.string()),
    ]
    for m in study.metrics:
        fields.append(
            pa.field(
                m,
                pa.float64(),
                metadata={"role": "metric", "unit": METRICS[m].unit, "description": METRICS[m].description},
            )
        )
    for name in VALIDITY:
        fields.append(
            pa.field(
                name,
                pa.int64(),
                metadata={"role": "validity", "description": "episodes the FMU's validity monitor counted"},
            )
        )
    if study.keep:
        for n in ("time", *study.keep):
            fields.append(pa.field(f"ts:{n}", pa.list_(pa.float64()), metadata={"role": "series"}))
    fields += [
        pa.field("fmu_sha256", pa.string()),
        pa.field("run_worker", pa.string()),
        pa.field("run_wall_s", pa.float64(), metadata={"unit": "s"}),
        pa.field("run_cpu_s", pa.float64(), metadata={"unit": "s"}),
        pa.field("run_fmu_cpu_s", pa.float64(), metadata={"unit": "s"}),
    ]
    return pa.schema(fields, metadata={"format": FORMAT_VERSION, "study": study.name})


def _coerce(value, typ):
    if value is None:
        return None
    if typ == pa.string() and not isinstance(value, str):
        return str(value)
    if typ == pa.float64() and isinstance(value, int):
        return float(value)
    return value


class ResultStore:
    """The results/ folder of one sweep."""

    def __init__(self, out_dir):
        self.dir = Path(out_dir) / "results"
        self._seq = 0

    def part_files(self) -> list[Path]:
        if not self.dir.is_dir():
            return []
        return sorted(p for p in self.dir.glob("part-*.parquet") if p.is_file())

    def write_part(self, rows: list[dict], schema: pa.Schema) -> Path:
        """Write rows as one new part file, atomically; returns its path."""
        self.dir.mkdir(parents=True, exist_ok=True)
        cols = {f.name: [_coerce(r.get(f.name), f.type) for r in rows] for f in schema}
        table = pa.Table.from_pydict(cols, schema=schema)
        self._seq += 1
        stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime()) + f"{time.time() % 1:.6f}"[1:]
        name = f"part-{stamp}-{os.getpid()}-{self._seq:05d}.parquet"
        tmp = self.dir / f".{name}.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, self.dir / name)
        return self.dir / name

    def read_all(self, warn=None) -> pa.Table | None:
        """Every row of every readable part, oldest part first (duplicates kept)."""
        warn = warn or (lambda m: print(f"warning: {m}", file=sys.stderr))
        tables = []
        for p in self.part_files():
            try:
                tables.append(pq.read_table(p))
            except Exception as e:  # noqa: BLE001 - a damaged part only costs a re-run
                warn(f"ignoring unreadable result part {p.name}: {e}")
        if not tables:
            return None
        return pa.concat_tables(tables, promote_options="permissive")

    def latest(self, warn=None) -> pa.Table | None:
        """One row per case id: the newest."""
        t = self.read_all(warn)
        if t is None:
            return None
        last = {}
        for i, cid in enumerate(t.column("case_id").to_pylist()):
            last[cid] = i
        return t.take(sorted(last.values()))

    def clear(self):
        for p in self.part_files():
            p.unlink()
        if self.dir.is_dir():
            for p in self.dir.glob(".part-*.tmp"):
                p.unlink()


def load_results(out_dir, cases=None, warn=None) -> pa.Table | None:
    """The results of a sweep folder, one row per case.

    cases: if given (Study.cases()), only rows of these cases, in their order
    (rows of cases no longer in the study are left out)."""
    t = ResultStore(out_dir).latest(warn)
    if t is None or cases is None:
        return t
    pos = {c.case_id: i for i, c in enumerate(cases)}
    ids = t.column("case_id").to_pylist()
    keep = sorted((pos[cid], i) for i, cid in enumerate(ids) if cid in pos)
    return t.take([i for _, i in keep])


class BatchWriter:
    """Buffers rows and writes a part every `batch_size` rows or `max_age_s`
    seconds, and on flush()."""

    def __init__(
        self, store: ResultStore, schema, batch_size=64, max_age_s=30.0, extra=None, before_first_write=None
    ):
        self.store, self.schema = store, schema
        self.before_first_write = before_first_write
        self.batch_size, self.max_age_s = max(1, int(batch_size)), max_age_s
        self.extra = extra or {}
        self.rows, self.t_first = [], None
        self.parts, self.written = [], 0

    def add(self, row: dict):
        row.update(self.extra)
        if not self.rows:
            self.t_first = time.monotonic()
        self.rows.append(row)
        if len(self.rows) >= self.batch_size or time.monotonic() - self.t_first >= self.max_age_s:
            self.flush()

    def flush(self):
        if self.rows:
            if self.before_first_write is not None:
                self.before_first_write()
                self.before_first_write = None
            self.parts.append(self.store.write_part(self.rows, self.schema))
            self.written += len(self.rows)
            self.rows = []
