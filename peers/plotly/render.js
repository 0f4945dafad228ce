#!/usr/bin/env node
// fcv's browser peer of technique parcoords (accelerated/parcoords/plotly_peer.cpp): plotly.js's
// WebGL parcoords trace in Debian's chromium, headless, driven by puppeteer-core. Nothing is
// downloaded at run time: plotly.js-dist-min and puppeteer-core come from `npm ci` here
// (package-lock.json), the browser is /usr/bin/chromium (or $FCV_CHROMIUM).
//
// Line protocol (the one of bench/runner/peer_process.h; lines to stdout not starting with
// "fcv-peer " are ignored by fcv):
//   fcv:   load <spec.json>          once: the table (already normalized, see below) and the layout
//   peer:  fcv-peer ready <bytes> <first_ms>   after the first, untimed frame (shader compilation)
//   fcv:   frame <out.png | ->       render one frame; write the page's pixels as PNG when a file is named
//   peer:  fcv-peer frame <ms> {"page_ms": x, "rows": n, ...}
//   fcv:   quit
//   peer:  fcv-peer input-error <message>  (a spec plotly cannot draw) | fcv-peer error <message>
//
// spec.json: {"width", "height", "margin": {"l", "r", "t", "b"}, "rows", "dims": n,
//   "values": "file.f32" (rows x dims float32 little-endian, dimension-major: all rows of axis 0,
//   then axis 1, ...; the normalized axis coordinate in [0, 1], 1 at the top),
//   "doi": "file.f32" (rows float32), "focus_threshold": 0.5, "context_color": [r, g, b] (0..1),
//   "focus_color": [r, g, b], "context_opacity": a, "background": [r, g, b], "axes": true|false,
//   "axis_color": [r, g, b]}
//
// What is drawn: one parcoords trace with every dimension's range [0, 1] (fcv's mapping, flips,
// scales and pans are applied before, in fcv), line.color = the DOI on a two-stop colour scale
// context -> focus, and one more dimension holding the DOI with constraintrange
// [focus_threshold, 1], its axis just past the frame's right edge (the page is widened; plotly
// ignores the constraint of a hidden dimension): rows below it are plotly's "unselected" lines (context colour and
// opacity, alpha-blended in row order), rows at or above it its selected lines (opaque, depth
// sorted, drawn over the unselected ones). Tick labels, axis titles and range texts are hidden;
// the axis lines are either hidden ("axes": false) or drawn as plotly draws them, restyled to
// fcv's axis colour with 1 px width.
// A frame: plotly's brushing redraw, every line layer's own render(panels, true) (what its
// axis-brush and axis-drag handlers call per mouse move; Plotly.restyle/redraw rebuild the
// layers and recompile their shaders, seconds a call on SwiftShader), then waiting for every
// animation frame plotly scheduled (it draws 5000 lines a frame) and a 1-pixel readback from
// each canvas (GPU finished). page_ms is that, measured in the page; fcv times the request.
'use strict';
const fs = require('fs');
const path = require('path');
const readline = require('readline');

function say(line) { process.stdout.write('fcv-peer ' + line.replace(/[\r\n]+/g, ' ') + '\n'); }
function oneLine(e) { return String(e && e.message ? e.message : e).replace(/[\r\n]+/g, ' '); }

class InputError extends Error {}

let puppeteer;
try {
  puppeteer = require('puppeteer-core');
} catch (e) {
  say('error the plotly peer needs its node modules: run `npm ci` in ' + __dirname + ' (' + oneLine(e) + ')');
  process.exit(3);
}
const plotlyPath = path.join(__dirname, 'node_modules', 'plotly.js-dist-min', 'plotly.min.js');

let browser = null, page = null, spec = null;

function colour(c) { return 'rgb(' + c.map((v) => Math.round(255 * v)).join(',') + ')'; }

async function load(file) {
  spec = JSON.parse(fs.readFileSync(file, 'utf8'));
  const base = path.dirname(file);
  const rows = spec.rows, dims = spec.dims;
  // plotly's WebGL parcoords packs up to 60 dimensions (constants.maxDimensionCount); one is ours.
  if (!(dims >= 2 && dims <= 59)) throw new InputError('plotly parcoords draws 2 to 59 axes (60 with the hidden DOI dimension), the scene has ' + dims);
  const values = fs.readFileSync(path.resolve(base, spec.values));
  const doi = fs.readFileSync(path.resolve(base, spec.doi));
  if (values.length !== rows * dims * 4 || doi.length !== rows * 4) throw new Error('plotly peer: the value files do not hold ' + rows + ' x ' + dims + ' floats');
  // Page width: fcv's axes at margin.l + P i / dims (i < dims), the DOI axis at margin.l + P.
  const lastX = spec.width - spec.margin.r;
  const plotWidth = (lastX - spec.margin.l) * dims / (dims - 1);
  spec.page_width = Math.ceil(spec.margin.l + plotWidth) + 2;
  spec.page_margin_r = spec.page_width - spec.margin.l - plotWidth;
  const exe = process.env.FCV_CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(exe)) throw new Error('the plotly peer needs chromium at ' + exe + ' (apt-get install chromium; FCV_CHROMIUM overrides)');
  if (!fs.existsSync(plotlyPath)) throw new Error('the plotly peer needs ' + plotlyPath + ': run `npm ci` in ' + __dirname);
  browser = await puppeteer.launch({
    executablePath: exe,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-gl=swiftshader', '--enable-unsafe-swiftshader', '--disable-dev-shm-usage',
           '--hide-scrollbars', '--force-device-scale-factor=1'],
    defaultViewport: {width: spec.page_width + 1, height: spec.height, deviceScaleFactor: 1},
    protocolTimeout: 900000,  // a hung page answers with an error, it does not hang fcv
  });
  page = await browser.newPage();
  page.on('pageerror', (e) => process.stderr.write('plotly peer page error: ' + oneLine(e) + '\n'));
  await page.setContent('<!DOCTYPE html><html><head><style>html,body{margin:0;padding:0;overflow:hidden;background:' + colour(spec.background) +
                        '}</style></head><body><div id="gd"></div></body></html>');
  await page.addScriptTag({path: plotlyPath});
  const t0 = Date.now();
  await page.evaluate(async (s, valuesB64, doiB64) => {
    const bytes = (b64) => { const bin = atob(b64); const u = new Uint8Array(bin.length); for (let i = 0; i < bin.length; ++i) u[i] = bin.charCodeAt(i); return u.buffer; };
    const v = new Float32Array(bytes(valuesB64));
    const doi = new Float32Array(bytes(doiB64));
    const rgb = (c) => 'rgb(' + c.map((x) => Math.round(255 * x)).join(',') + ')';
    const dimensions = [];
    for (let a = 0; a < s.dims; ++a)
      dimensions.push({label: '', values: v.subarray(a * s.rows, (a + 1) * s.rows), range: [0, 1], tickvals: [], ticktext: []});
    // The DOI as one more dimension, its axis just past the frame's right edge (plotly ignores
    // the constraint range of a hidden dimension): the plot is widened so that fcv's axes keep
    // their positions and the extra gap falls outside the captured frame.
    dimensions.push({label: '', values: doi, range: [0, 1], constraintrange: [s.focus_threshold, 1]});
    // Track plotly's requestAnimationFrame chain (it draws big tables in blocks of lines, one block a frame).
    window.__pending = new Set();
    const raf = window.requestAnimationFrame.bind(window), caf = window.cancelAnimationFrame.bind(window);
    window.requestAnimationFrame = (cb) => { const id = raf((t) => { window.__pending.delete(id); cb(t); }); window.__pending.add(id); return id; };
    window.cancelAnimationFrame = (id) => { window.__pending.delete(id); caf(id); };
    window.__settle = async () => {
      while (window.__pending.size) await new Promise((r) => raf(r));
      for (const c of document.querySelectorAll('canvas')) {
        const gl = c.getContext('webgl') || c.getContext('experimental-webgl');
        if (gl) gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      }
    };
    const style = document.createElement('style');
    style.textContent = '.parcoords .axis-heading, .parcoords .axis-extent, .parcoords .axis .tick, .parcoords .axis text, .parcoords .axis-brush { display: none !important; }\n' +
      (s.axes ? '.parcoords .axis .domain { stroke: ' + rgb(s.axis_color) + ' !important; stroke-width: 1px !important; stroke-opacity: 1 !important; }\n'
              : '.parcoords .y-axis { display: none !important; }\n');
    document.head.appendChild(style);
    window.__data = [{
      type: 'parcoords', dimensions,
      line: {color: doi, colorscale: [[0, rgb(s.context_color)], [1, rgb(s.focus_color)]], cmin: 0, cmax: 1, showscale: false},
      unselected: {line: {color: rgb(s.context_color), opacity: s.context_opacity}},
      labelfont: {size: 1}, tickfont: {size: 1}, rangefont: {size: 1},
    }];
    window.__layout = {width: s.page_width, height: s.height, margin: {l: s.margin.l, r: s.page_margin_r, t: s.margin.t, b: s.margin.b, pad: 0, autoexpand: false},
                       paper_bgcolor: rgb(s.background), plot_bgcolor: rgb(s.background), showlegend: false};
    await Plotly.newPlot('gd', window.__data, window.__layout, {staticPlot: true, displayModeBar: false, responsive: false});
    await window.__settle();
  }, spec, values.toString('base64'), doi.toString('base64'));
  // A second untimed frame (warm-up of the redraw path).
  await frame(null);
  say('ready ' + (values.length + doi.length) + ' ' + (Date.now() - t0));
}

async function frame(out) {
  const pageMs = await page.evaluate(async () => {
    const t = performance.now();
    // plotly's brushing redraw: every line layer's render(panels, setChanged = true), as its
    // axis-brush and axis-drag handlers call it (the canvases' d3 data hold the layers).
    const layers = [...document.querySelectorAll('canvas')].map((c) => c.__data__).filter((d) => d && d.lineLayer && d.viewModel);
    if (!layers.length) throw new Error('plotly peer: no parcoords line layers in the page');
    for (const d of layers) d.lineLayer.render(d.viewModel.panels, true);
    await window.__settle();
    return performance.now() - t;
  });
  if (out) await page.screenshot({path: out, type: 'png', clip: {x: 0, y: 0, width: spec.width, height: spec.height}, omitBackground: false});
  return pageMs;
}

async function main() {
  const rl = readline.createInterface({input: process.stdin, terminal: false});
  for await (const line of rl) {
    try {
      if (line === 'quit') break;
      if (line.startsWith('load ')) {
        await load(line.slice(5));
      } else if (line.startsWith('frame ')) {
        if (!page) throw new Error('plotly peer: frame before load');
        const file = line.slice(6);
        const ms = await frame(file === '-' ? null : file);
        say('frame ' + ms.toFixed(3) + ' ' + JSON.stringify({page_ms: ms, rows: spec.rows}));
      } else {
        throw new Error("plotly peer: unknown request '" + line + "'");
      }
    } catch (e) {
      say((e instanceof InputError ? 'input-error ' : 'error ') + oneLine(e));
      break;
    }
  }
  if (browser) await browser.close().catch(() => {});
  process.exit(0);
}

main().catch((e) => { say('error ' + oneLine(e)); process.exit(3); });
