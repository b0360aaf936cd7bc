// How soon the viewer shows a model's first LOD and its last, in headless Chromium:
//   node tests/viewer/first_lod_time.mjs http://127.0.0.1:8080/ MODEL [RUNS]
// Each run opens the page in a fresh tab; times are from the start of the page's navigation
// (performance.now() in the page) to the first LOD drawn and to the last one drawn.
import { launchBrowser, openViewer } from './browser.mjs';

const [base, model, runsText = '3'] = process.argv.slice(2);
const browser = await launchBrowser();
try {
  for (let run = 0; run < Number(runsText); ++run) {
    const { page, state } = await openViewer(browser.context, base, { model });
    console.log(JSON.stringify({
      run, phase: state.phase, error: state.error, first_lod_ms: Math.round(state.firstLodMs),
      last_lod_ms: Math.round(state.lastLodMs), lods: state.lods.length,
      bytes: state.bytesReceived, faces: state.faces,
      decode_ms: state.decodeMs.map((ms) => Math.round(ms)),
    }));
    await page.close();
  }
} finally {
  await browser.close();
}
