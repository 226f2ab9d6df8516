// ktx-parse (the KTX2 parser glTF-Transform uses) against glint's KTX2 files (run by
// crates/glint/tests/engines.rs).
//
//   node ktx_check.mjs SPEC.json
//
// SPEC.json: [{ "path", "vk_format", "faces", "levels", "width" }]. Each file must parse,
// have that format, face count, level count and size, a linear RGBSDA data format
// descriptor with one sample per channel, KTXorientation "rd" and a KTXwriter, and
// `write(read(bytes), { keepWriter: true })` must give the same bytes. Prints one JSON line per file; exits 1 if
// any check fails.
import { read, write, KHR_DF_MODEL_RGBSDA, KHR_DF_TRANSFER_LINEAR } from 'ktx-parse';
import { readFileSync } from 'node:fs';

const spec = JSON.parse(readFileSync(process.argv[2], 'utf8'));
let failed = 0;
for (const s of spec) {
  const bytes = new Uint8Array(readFileSync(s.path));
  const problems = [];
  let c;
  try {
    c = read(bytes);
  } catch (e) {
    problems.push(`read: ${e}`);
  }
  if (c) {
    const expect = (what, got, want) => { if (got !== want) problems.push(`${what} ${got}, expected ${want}`); };
    expect('vkFormat', c.vkFormat, s.vk_format);
    expect('faceCount', c.faceCount, s.faces);
    expect('levels', c.levels.length, s.levels);
    expect('pixelWidth', c.pixelWidth, s.width);
    expect('pixelHeight', c.pixelHeight, s.width);
    const dfd = c.dataFormatDescriptor[0];
    expect('colorModel', dfd.colorModel, KHR_DF_MODEL_RGBSDA);
    expect('transferFunction', dfd.transferFunction, KHR_DF_TRANSFER_LINEAR);
    // R, G, B, A; for E5B9G9R9 each of R, G, B as mantissa and shared exponent (KDFS 5.6);
    // B10G11R11 packs R, G, B (no alpha).
    expect("DFD samples", dfd.samples.length, s.vk_format === 123 ? 6 : s.vk_format === 122 ? 3 : 4);
    const kv = c.keyValue;
    expect('KTXorientation', kv.KTXorientation, 'rd');
    if (typeof kv.KTXwriter !== 'string' || !kv.KTXwriter.startsWith('glint')) problems.push(`KTXwriter ${kv.KTXwriter}`);
    // Level sizes halve down the chain.
    c.levels.forEach((l, k) => {
      const w = Math.max(1, s.width >> k);
      const texel = s.vk_format === 109 ? 16 : s.vk_format === 97 ? 8 : 4;
      const want = w * w * texel * s.faces;
      if (l.levelData.byteLength !== want) problems.push(`level ${k}: ${l.levelData.byteLength} bytes, expected ${want}`);
    });
    const again = write(c, { keepWriter: true });
    const same = again.length === bytes.length && again.every((b, i) => b === bytes[i]);
    if (!same) problems.push(`write(read(bytes)) differs (${again.length} vs ${bytes.length} bytes)`);
  }
  if (problems.length) failed++;
  console.log(JSON.stringify({ path: s.path, ok: problems.length === 0, problems }));
}
process.exit(failed ? 1 : 0);
