// presets.mjs — the Run tab's preset selector (see presets.sh). Expected values come from the
// daemon's model description and its stored run, never from constants of the page.
import { api, check, deadline, finish, launch, open, runForm } from "./lib.mjs";

deadline(200);
const models = (await api("/v1/models")).models;
const withPresets = models.find((m) => m.presets.length > 0);
const without = models.find((m) => m.presets.length === 0);
const b = await launch(), page = b.page;

check("some model has a preset (pull's paper_fit)", withPresets !== undefined);
const M = withPresets.name, P = withPresets.presets[0];
await open(page, `?model=${M}`);
const options = await page.$$eval("#preset option", (os) => os.map((o) => o.value));
check(`the selector offers defaults and ${M}'s presets (${options.join(", ")})`,
  JSON.stringify(options) === JSON.stringify(["", ...withPresets.presets.map((p) => p.name)]));
await page.selectOption("#preset", P.name);
for (const [name, value] of Object.entries(P.values)) {
  const shown = await page.inputValue("#p-" + name);
  check(`choosing ${P.name} sets ${name} = ${value} (form: ${shown})`, String(shown) === String(value));
}
check("the preset's doc is shown", (await page.textContent("#preset-doc")) === P.doc);
check("the run finishes", (await runForm(page)) === "done");
const id = await page.getAttribute("#run-id", "data-id");
const stored = await api("/v1/runs/" + id);
check(`the daemon's result names the preset (${stored.result && stored.result.preset})`,
  stored.result && stored.result.preset === P.name);
check("the run link carries the preset", (await page.getAttribute("#run-link", "href")).includes("preset=" + P.name));
await page.selectOption("#preset", "");
const p0 = Object.keys(P.values)[0], def = withPresets.params.find((p) => p.name === p0).default;
check(`back to defaults: ${p0} = ${def}`, String(await page.inputValue("#p-" + p0)) === String(def));
if (without) {
  await open(page, `?model=${without.name}`);
  check(`${without.name} has no presets: the selector is off`, await page.isDisabled("#preset"));
}
await finish(b);
