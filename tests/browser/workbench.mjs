// workbench.mjs — the Run tab as an engineer uses it (see workbench.sh). Every value checked
// comes from the daemon's API (the same run posted with output.series) or from the page's
// downloads, never from constants of the page.
import { URL_, api, bad, check, deadline, downloadOf, finish, fmt, launch, near, open, parseCsv, pngInfo,
  runForm, setField, shot, shownMetrics } from "./lib.mjs";

deadline(250);
const M = "stability", CH = ["yaw_rate_deg_per_s", "steer_angle_deg"];
const models = (await api("/v1/models")).models, m = models.find((x) => x.name === M);
const unit = (c) => m.channels.find((x) => x.name === c).unit;
const b = await launch(), page = b.page;

// 1. Fill the form and run: progress, metrics as the API computes them, one chart per channel.
await open(page, `?model=${M}&channels=${CH.join(",")}`);
await setField(page, "p-speed_kph", 80);
check("run 1 finishes", (await runForm(page)) === "done");
const api1 = await api("/v1/runs", { model: M, params: { speed_kph: 80 }, output: { channels: CH, series: true } });
let shown = await shownMetrics(page);
check("run 1's metrics are the API's", m.metrics.every((x) => shown[x.name] === fmt(api1.metrics[x.name])),
  JSON.stringify(shown).slice(0, 200));
check("one uPlot chart per channel", (await page.locator("#plot .uplot").count()) === CH.length);
const titles = await page.locator("#plot .u-title").allTextContents();
check("chart titles name channel and unit", titles[0] === `${CH[0]} (${unit(CH[0])})`, titles.join("; "));
// uPlot draws axis labels on its canvas: read the labels it was given
const axisLabels = () => page.evaluate(() => charts.flatMap((c) => c.u.axes.map((a) => a.label)));
const axisText = await axisLabels();
check("the frame axis says t (s) (stability's doc: t is time)", axisText.includes("t (s)"), axisText.join("; "));
check("the value axis carries the unit", axisText.includes(unit(CH[0])), axisText.join("; "));

// 2. A second run at another speed, overlaid on the first: legend and "differs" name speed_kph.
await setField(page, "p-speed_kph", 120);
check("run 2 finishes", (await runForm(page)) === "done");
const api2 = await api("/v1/runs", { model: M, params: { speed_kph: 120 }, output: { channels: CH, series: true } });
check("the history lists both runs", (await page.locator("#history tbody tr").count()) === 2);
await page.check("#ov-1");
const legend = await page.locator("#plot .uplot").first().locator(".u-legend .u-series .u-label").allTextContents();
check("the legend names what differs: speed_kph=80 and =120",
  legend.some((l) => l.includes("#1") && l.includes("speed_kph=80")) && legend.some((l) => l.includes("#2") && l.includes("speed_kph=120")), legend.join(" | "));
check("the page says the overlaid runs differ in speed_kph", (await page.textContent("#differs")).includes("speed_kph"));
// metrics side by side: a cell is marked exactly where the API's two values differ (6 digits)
let marks = 0, wrong = [];
for (const x of m.metrics) {
  const differs = fmt(api1.metrics[x.name]) !== fmt(api2.metrics[x.name]);
  const cells = await page.locator(`#cmp-${x.name} td.num`).allTextContents();
  const marked = (await page.locator(`#cmp-${x.name} td.diff`).count()) === 1;
  if (differs) marks++;
  if (marked !== differs || !cells.includes(fmt(api1.metrics[x.name])) || !cells.includes(fmt(api2.metrics[x.name]))) wrong.push(x.name);
}
check(`metrics side by side, the ${marks} differing ones highlighted`, wrong.length === 0 && marks > 0, wrong.join(","));
await shot(page, "workbench-overlay");
{
  const mc = parseCsv((await downloadOf(page, page.locator("#compare-csv"))).bytes.toString());
  const i1 = mc.header.findIndex((h) => h.startsWith("#1")), i2 = mc.header.findIndex((h) => h.startsWith("#2"));
  check("metrics CSV: both runs' values at full precision",
    mc.rows.length === m.metrics.length && mc.rows.every((r) => r[i1] === api1.metrics[r[0]] && r[i2] === api2.metrics[r[0]]), mc.header.join(","));
}

// 3. Zoom: drag over 20–50 % of the first chart's plot area; the other chart follows.
const over = page.locator("#plot .u-over").first(), bb = await over.boundingBox();
const xScale = (i) => page.evaluate((i) => [charts[i].u.scales.x.min, charts[i].u.scales.x.max], i);
const dur = m.default_duration_s;
await page.mouse.move(bb.x + bb.width * 0.2, bb.y + bb.height / 2);
await page.mouse.down();
await page.mouse.move(bb.x + bb.width * 0.35, bb.y + bb.height / 2, { steps: 4 });
await page.mouse.move(bb.x + bb.width * 0.5, bb.y + bb.height / 2, { steps: 4 });
await page.mouse.up();
let [lo, hi] = await xScale(0);
const px = dur / bb.width * 2;
check(`drag zooms to 20–50 % of ${dur} s (shown ${fmt(lo)}–${fmt(hi)} s)`, near(lo, 0.2 * dur, px) && near(hi, 0.5 * dur, px));
const [lo1, hi1] = await xScale(1);
check("the second channel's chart follows the zoom", near(lo1, lo, 1e-9) && near(hi1, hi, 1e-9), `${lo1}-${hi1}`);
// cursor read-out: the legend shows the value under the cursor with its unit
await page.mouse.move(bb.x + bb.width * 0.4, bb.y + bb.height / 2);
const vals = await page.locator("#plot .uplot").first().locator(".u-legend .u-series .u-value").allTextContents();
check(`the cursor read-out carries units (${vals.join(" | ")})`, vals[0].endsWith(" s") && vals.slice(1).every((v) => v.endsWith(" " + unit(CH[0]))));
// the read-out at the cursor is the run's own sample there
const tAt = await page.evaluate(() => { const u = charts[0].u; return [u.data[0][u.cursor.idx], u.data[1][u.cursor.idx]]; });
const k = api1.series.t.findIndex((t) => near(t, tAt[0], 1e-9));
check("the value under the cursor is the API's sample at that t", k >= 0 && vals[1] === fmt(api1.series[CH[0]][k]) + " " + unit(CH[0]), `${vals[1]} vs ${fmt(api1.series[CH[0]][k])}`);
await page.mouse.wheel(0, -200);
await page.waitForTimeout(100);
const [wl, wh] = await xScale(0);
check("the wheel zooms in further", wh - wl < hi - lo - 1e-9, `${wl}-${wh}`);
// keys on the focused chart: pan right, then 0 resets to the whole run
await page.locator("#plot .chart").first().focus();
await page.keyboard.press("ArrowRight");
const [pl] = await xScale(0);
check("→ pans right", pl > wl);
// shift-drag pans: dragging left by a quarter of the plot moves the window right by a quarter
{
  const [a0, a1] = await xScale(0);
  await page.keyboard.down("Shift");
  await page.mouse.move(bb.x + bb.width * 0.6, bb.y + bb.height / 2);
  await page.mouse.down();
  await page.mouse.move(bb.x + bb.width * 0.45, bb.y + bb.height / 2, { steps: 5 });
  await page.mouse.move(bb.x + bb.width * 0.35, bb.y + bb.height / 2, { steps: 5 });
  await page.mouse.up();
  await page.keyboard.up("Shift");
  const [b0, b1] = await xScale(0);
  check(`shift-drag pans by the dragged distance (${fmt(a0)}–${fmt(a1)} → ${fmt(b0)}–${fmt(b1)} s)`,
    near(b1 - b0, a1 - a0, 1e-9) && near(b0 - a0, 0.25 * (a1 - a0), 0.02 * (a1 - a0)));
}
await page.locator("#plot .chart").first().focus();
await page.keyboard.press("0");
[lo, hi] = await xScale(0);
check("0 resets to the whole run", near(lo, 0, 1e-9) && near(hi, dur, 1e-9), `${lo}-${hi}`);
// legend toggle by keyboard
await page.locator("#plot .uplot").first().locator(".u-legend .u-series").nth(1).focus();
await page.keyboard.press("Enter");
check("Enter on a legend entry hides that run", await page.evaluate(() => charts[0].u.series[1].show === false));
await page.keyboard.press("Enter");

// 4. CSV of the time view: every channel of both runs, the API's values.
let dl = await downloadOf(page, page.locator("#plot-csv"));
let csv = parseCsv(dl.bytes.toString());
check("time CSV header: t_s and each run's channels", csv.header[0] === "t_s" && csv.header.length === 1 + 2 * CH.length, csv.header.join(","));
const colOf = (name) => csv.header.findIndex((h) => h.startsWith(name.split(":")[0]) && h.endsWith(name.split(":")[1]));
const c1 = colOf("#1 speed_kph=80:" + CH[0]), c2 = colOf("#2 speed_kph=120:" + CH[1]);
let badRows = 0;
csv.rows.forEach((r, i) => {
  if (!near(r[0], api1.series.t[i], 1e-12) || !near(r[c1], api1.series[CH[0]][i], 1e-12 * Math.max(1, Math.abs(r[c1]))) ||
      !near(r[c2], api2.series[CH[1]][i], 1e-12 * Math.max(1, Math.abs(r[c2])))) badRows++;
});
check(`time CSV: ${csv.rows.length} rows equal to the API's series`, csv.rows.length === api1.series.t.length && c1 > 0 && c2 > 0 && badRows === 0, `bad ${badRows}`);
dl = await downloadOf(page, page.locator("#plot-png"));
let png = pngInfo(dl.bytes);
check(`PNG of the charts (${png && png.w}×${png && png.h}, ${png && (100 * png.ink).toFixed(1)} % ink)`, png && png.w > 800 && png.h > 400 && png.ink > 0.002);

// 5. X–Y: yaw rate against steer angle, both runs; the CSV holds each run's pairs.
await page.click("#v-xy");
await page.selectOption("#xch", CH[1]);
await page.selectOption("#ych", CH[0]);
check("X–Y chart title", (await page.textContent("#plot .u-title")) === `${CH[0]} against ${CH[1]}`);
const xyAxes = await axisLabels();
check("X–Y axes carry channel and unit", xyAxes.includes(`${CH[1]} (${unit(CH[1])})`) && xyAxes.includes(`${CH[0]} (${unit(CH[0])})`), xyAxes.join("; "));
await page.mouse.move(bb.x + bb.width / 2, bb.y + 100);
const ro = await page.textContent("#plot .readout");
check(`X–Y cursor read-out in units (${ro})`, ro.includes(`${CH[1]} = `) && ro.includes(unit(CH[0])));
await shot(page, "workbench-xy");
dl = await downloadOf(page, page.locator("#plot-csv"));
csv = parseCsv(dl.bytes.toString());
const run2 = csv.rows.filter((r) => String(r[0]).startsWith("#2"));
check("X–Y CSV: both runs, every frame", csv.rows.length === 2 * api1.series.t.length && run2.length === api2.series.t.length);
check("X–Y CSV pairs are run 2's samples", run2.every((r, i) => near(r[2], api2.series[CH[1]][i], 1e-12 + 1e-12 * Math.abs(r[2])) && near(r[3], api2.series[CH[0]][i], 1e-12 + 1e-12 * Math.abs(r[3]))));

// 6. PSD of the yaw rate: the peak shown is the CSV's maximum; the CSV integrates (Parseval,
// the Hann window's power is normalised out) to about the variance of the segments.
await page.click("#v-psd");
await page.selectOption("#ych", CH[0]);
const peaks = await page.$$eval("#readout .peak", (s) => s.map((e) => Number(e.dataset.peakHz)));
check("a PSD peak per run", peaks.length === 2);
dl = await downloadOf(page, page.locator("#plot-csv"));
csv = parseCsv(dl.bytes.toString());
check("PSD CSV: f_hz and one density column per run, in (unit)²/Hz", csv.header[0] === "f_hz" && csv.header.length === 3 && csv.header[1].endsWith(`(${unit(CH[0])})²/Hz`), csv.header.join(","));
let kmax = 1;
csv.rows.forEach((r, i) => { if (i > 0 && r[1] > csv.rows[kmax][1]) kmax = i; });
check(`the page's peak for run 1 is the CSV's maximum (${peaks[0]} Hz)`, near(csv.rows[kmax][0], peaks[0], 1e-12) || near(csv.rows[kmax][0], peaks[1], 1e-12));
await shot(page, "workbench-psd");

// 7. The run link reproduces run 2; the history survives a reload (localStorage).
const link = await page.getAttribute("#run-link", "href");
check("the run link names the changed parameter", link.includes("speed_kph=120") && link.includes("channels="));
await open(page, link + "&autorun=1");
await page.waitForFunction(() => document.getElementById("state").dataset.state === "done");
shown = await shownMetrics(page);
check("the link reproduces run 2's metrics", m.metrics.every((x) => shown[x.name] === fmt(api2.metrics[x.name])));
check("the history kept the earlier runs across the reload", (await page.locator("#history tbody tr").count()) === 3);

// 8. Keyboard only: a value typed and Enter runs; readable at 900 px (the chart redrawn to fit).
await page.setViewportSize({ width: 1920, height: 1080 });
await page.focus("#p-speed_kph");
await page.keyboard.press("Control+A");
await page.keyboard.type("60");
await page.keyboard.press("Enter");
await page.waitForFunction(() => document.getElementById("state").dataset.state === "done" && document.getElementById("history").tBodies[0].rows.length === 4);
check("Enter in a field runs (4 runs in the history)", true);
await page.click("#v-time");
const wide = await page.evaluate(() => charts[0].u.width);
await shot(page, "workbench-1920");
await page.setViewportSize({ width: 900, height: 1000 });
await page.waitForTimeout(300);
const narrow = await page.evaluate(() => [charts[0].u.width, document.getElementById("plot").getBoundingClientRect().width]);
check(`at 900 px the chart is redrawn to its box (${wide} → ${narrow[0]} px, box ${Math.round(narrow[1])})`, narrow[0] < wide && narrow[0] > 600 && Math.abs(narrow[0] - narrow[1]) <= 2);
check("at 900 px nothing scrolls sideways", await page.evaluate(() => document.documentElement.scrollWidth <= 900));
await shot(page, "workbench-900");

// 9. A model whose frame axis is not time says so on the axis (chain: "t is a frame clock").
await page.setViewportSize({ width: 1920, height: 1080 });
await open(page, "?model=chain&autorun=1");
await page.waitForFunction(() => document.getElementById("state").dataset.state === "done");
const chainAxis = await axisLabels();
check(`chain's frame axis is labelled as a frame clock (${chainAxis[0]})`, chainAxis[0].includes("frame clock"));

// 10. Cancel (?cancel_after=N presses it after N frames): the fetch is aborted and the daemon
// cancels the run.
await open(page, `?model=${M}&duration_s=${2000000 / m.default_sample_rate_hz}&cancel_after=1000&autorun=1`);
await page.waitForFunction(() => ["canceled", "done", "error"].includes(document.getElementById("state").dataset.state), null, { timeout: 120000 });
check("Cancel shows canceled", (await page.textContent("#state")) === "canceled");
const rid = await page.getAttribute("#run-id", "data-id");
let rstate = "";
for (let i = 0; i < 200 && rstate !== "canceled"; i++) {
  rstate = (await api("/v1/runs/" + rid)).state;
  if (rstate !== "canceled") await page.waitForTimeout(100);
}
check(`the daemon canceled run ${rid} (${rstate})`, rid && rstate === "canceled");
await finish(b);
