# The frames a running (or interrupted) run has written so far, as one
# frames.parquet that the other tools read: sph-run keeps them in
# RUN/.frames.parts/part-*.parquet until the run ends (the last part,
# still open, is *.partial and left out).
# Usage: python3 tools/frames_so_far.py RUN_DIR OUT_DIR  (pyarrow)
import glob, os, sys
import pyarrow as pa, pyarrow.parquet as pq
run, out = sys.argv[1], sys.argv[2]
parts = sorted(glob.glob(f'{run}/.frames.parts/part-*.parquet'))
if not parts:
    sys.exit(f'{run}: no finished frame parts in {run}/.frames.parts')
table = pa.concat_tables([pq.read_table(p) for p in parts])
table = table.replace_schema_metadata(pq.read_metadata(parts[0]).metadata)
os.makedirs(out, exist_ok=True)
pq.write_table(table, f'{out}/frames.parquet')
t = table.column('t').to_numpy()
print(f'{out}/frames.parquet: {len(parts)} parts, t = {t.min():.2f} .. {t.max():.2f} s')
