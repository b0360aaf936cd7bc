// Number formats the viewer shows and reads.

const UNITS = { '': 1, k: 1e3, m: 1e6, g: 1e9, ki: 1024, mi: 1024 ** 2, gi: 1024 ** 3 };

// "50k" (50,000), "50Ki" (51,200), "1200" -> bytes; "" -> null (no budget). Throws on junk.
export function parseByteSize(text) {
  const trimmed = text.trim();
  if (trimmed === '') return null;
  const match = /^(\d+(?:\.\d+)?)\s*([kmg]i?)?b?$/i.exec(trimmed);
  if (!match) throw new Error(`"${text}" is not a byte size (e.g. 1200, 50k, 2Mi)`);
  return Math.floor(Number(match[1]) * UNITS[(match[2] || '').toLowerCase()]);
}

export function formatBytes(bytes) {
  if (bytes < 1e4) return `${bytes} B`;
  if (bytes < 1e7) return `${(bytes / 1e3).toFixed(1)} kB`;
  return `${(bytes / 1e6).toFixed(2)} MB`;
}

// A LOD's stored distortion, when the catalog has it: relative RMS and Hausdorff distance.
export function formatError(lod) {
  const known = (value) => typeof value === 'number' && Number.isFinite(value);
  if (!lod || (!known(lod.rms) && !known(lod.hausdorff))) return 'n/a';
  const show = (value) => (known(value) ? value.toPrecision(3) : 'n/a');
  return `rms ${show(lod.rms)}, Hausdorff ${show(lod.hausdorff)}`;
}
