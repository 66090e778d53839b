// validate.mjs — offline checks of the Kubernetes manifests (run by tests/deploy/k8s.sh).
//
//   node validate.mjs REPO_DIR [FILE.yaml...]     (default: every REPO_DIR/deploy/k8s/*.yaml)
//
// 1. Schema: every document against the Kubernetes API schema of its apiVersion/kind, as
//    compiled into the npm package kubernetes-models (types, enums, required fields). That
//    package does not reject unknown fields, so every document is also type-checked by the
//    TypeScript compiler as an object literal of its kubernetes-types interface, whose
//    excess-property check rejects any field the API does not have (a typo, a wrong level).
// 2. Project rules: every pod runs non-root with a read-only root filesystem, no privilege
//    escalation and every capability dropped, and has resources; every ConfigMap and
//    PersistentVolumeClaim a pod mounts is defined in these files; probes on the daemon;
//    headless Services publish not-ready addresses; a daemon's args repeat none of the
//    flags the image's ENV already sets; STEERLABD_WORKERS comes from limits.cpu; the DDS
//    ConfigMap holds exactly deploy/cyclonedds/kubernetes.xml.
// Prints one line per check; exit 1 if any failed. With --pods, prints the containers of the
// Jobs as JSON instead (tests/deploy/container.sh runs their commands in the real image).
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import yaml from "js-yaml";
import ts from "typescript";

const args = process.argv.slice(2);
const podsMode = args[0] === "--pods";
if (podsMode) args.shift();
const repo = args.shift();
if (!repo) {
  console.error("usage: node validate.mjs [--pods] REPO_DIR [FILE.yaml...]");
  process.exit(2);
}
const files = args.length
  ? args
  : fs.readdirSync(path.join(repo, "deploy/k8s")).filter((f) => f.endsWith(".yaml"))
      .sort().map((f) => path.join(repo, "deploy/k8s", f));

let fails = 0;
const ok = (msg) => console.log(`ok   - ${msg}`);
const bad = (msg) => { console.log(`FAIL - ${msg}`); fails++; };
const check = (cond, msg) => (cond ? ok(msg) : bad(msg));

const docs = [];
for (const f of files) {
  let parsed;
  try {
    parsed = yaml.loadAll(fs.readFileSync(f, "utf8"));
  } catch (e) {
    bad(`${path.basename(f)}: YAML: ${e.message}`);
    continue;
  }
  for (const d of parsed) if (d) docs.push({ file: path.basename(f), doc: d });
}

// apiVersion "apps/v1" kind "Deployment" -> kubernetes-models/apps/v1/Deployment
async function schemaCheck({ file, doc }) {
  const name = `${file}: ${doc.kind} ${doc.metadata?.name}`;
  if (!doc.apiVersion || !doc.kind) return bad(`${name}: no apiVersion/kind`);
  const group = doc.apiVersion.includes("/") ? doc.apiVersion : `v1`;
  const modPath = doc.apiVersion.includes("/")
    ? `kubernetes-models/${group}/${doc.kind}`
    : `kubernetes-models/v1/${doc.kind}`;
  let mod;
  try {
    mod = await import(modPath);
  } catch (e) {
    return bad(`${name}: no schema for ${doc.apiVersion} ${doc.kind} (${e.message})`);
  }
  try {
    new mod[doc.kind](doc).validate();
    ok(`${name}: valid against the ${doc.apiVersion} ${doc.kind} schema`);
  } catch (e) {
    bad(`${name}: ${e.message}`);
  }
}

// Unknown fields: each document as `const dN: Kind = {...}` against kubernetes-types, compiled
// (no output) with the TypeScript compiler; each diagnostic is mapped back to its document.
const typesModule = { v1: "core/v1", "apps/v1": "apps/v1", "batch/v1": "batch/v1" };
function unknownFieldCheck() {
  const here = path.dirname(fileURLToPath(import.meta.url));
  const src = path.join(here, `.manifests-${process.pid}.ts`);
  const lines = [];
  const at = []; // [first line, last line, doc] per document
  docs.forEach(({ file, doc }, i) => {
    const mod = typesModule[doc.apiVersion];
    const name = `${file}: ${doc.kind} ${doc.metadata?.name}`;
    if (!mod) return bad(`${name}: no kubernetes-types module for ${doc.apiVersion}`);
    lines.push(`import type { ${doc.kind} as T${i} } from "kubernetes-types/${mod}";`);
    const body = JSON.stringify(doc, null, 1).split("\n");
    at.push([lines.length, lines.length + body.length - 1, name]);
    lines.push(`export const d${i}: T${i} = ${body[0]}`, ...body.slice(1));
  });
  fs.writeFileSync(src, lines.join("\n") + "\n");
  try {
    const program = ts.createProgram([src], { noEmit: true, strict: true, skipLibCheck: true,
      module: ts.ModuleKind.ESNext, moduleResolution: ts.ModuleResolutionKind.Node10 });
    const diags = ts.getPreEmitDiagnostics(program);
    const failed = new Set();
    for (const d of diags) {
      const line = d.file ? d.file.getLineAndCharacterOfPosition(d.start).line : -1;
      const owner = at.find(([a, b]) => line >= a && line <= b);
      const msg = ts.flattenDiagnosticMessageText(d.messageText, " ").slice(0, 300);
      bad(`${owner ? owner[2] : "manifests"}: ${msg}`);
      if (owner) failed.add(owner[2]);
    }
    for (const [, , name] of at)
      if (!failed.has(name)) ok(`${name}: no field the Kubernetes API does not have`);
  } finally {
    fs.rmSync(src, { force: true });
  }
}

// The pod template of a workload, or null.
const podSpec = (d) =>
  d.kind === "Deployment" || d.kind === "Job" ? d.spec?.template?.spec : null;

function rules() {
  const defined = { ConfigMap: new Set(), PersistentVolumeClaim: new Set() };
  for (const { doc } of docs) if (defined[doc.kind]) defined[doc.kind].add(doc.metadata.name);

  for (const { file, doc } of docs) {
    const spec = podSpec(doc);
    const name = `${file}: ${doc.kind} ${doc.metadata?.name}`;
    if (spec) {
      const psc = spec.securityContext || {};
      check(psc.runAsNonRoot === true, `${name}: pod runAsNonRoot`);
      for (const v of spec.volumes || []) {
        if (v.configMap)
          check(defined.ConfigMap.has(v.configMap.name), `${name}: ConfigMap ${v.configMap.name} is defined`);
        if (v.persistentVolumeClaim)
          check(defined.PersistentVolumeClaim.has(v.persistentVolumeClaim.claimName),
            `${name}: PersistentVolumeClaim ${v.persistentVolumeClaim.claimName} is defined`);
      }
      for (const c of spec.containers) {
        const sc = c.securityContext || {};
        const cn = `${name} container ${c.name}`;
        check(sc.readOnlyRootFilesystem === true, `${cn}: readOnlyRootFilesystem`);
        check(sc.allowPrivilegeEscalation === false, `${cn}: allowPrivilegeEscalation false`);
        check(JSON.stringify(sc.capabilities?.drop) === '["ALL"]', `${cn}: capabilities drop ALL`);
        check(c.resources?.limits?.cpu && c.resources?.limits?.memory && c.resources?.requests,
          `${cn}: resources set`);
        const mounts = new Set((spec.volumes || []).map((v) => v.name));
        for (const m of c.volumeMounts || [])
          check(mounts.has(m.name), `${cn}: volumeMount ${m.name} has a volume`);
        if (doc.kind === "Deployment") {
          // the image's ENTRYPOINT is ["steerlabd"] and its ENV sets these two
          const dup = (c.args || []).filter((a) => a === "--listen" || a === "--dds-config");
          check(!c.command && dup.length === 0,
            `${cn}: args add to the ENTRYPOINT without repeating its settings (${JSON.stringify(c.args)})`);
          for (const p of ["startupProbe", "readinessProbe", "livenessProbe"])
            check(c[p]?.httpGet?.path === "/healthz", `${cn}: ${p} on /healthz`);
          const w = (c.env || []).find((e) => e.name === "STEERLABD_WORKERS");
          check(w?.valueFrom?.resourceFieldRef?.resource === "limits.cpu",
            `${cn}: STEERLABD_WORKERS from limits.cpu (downward API)`);
          check(doc.spec.replicas === 1, `${name}: one replica per store`);
        }
      }
    }
    if (doc.kind === "Service" && doc.spec?.clusterIP === "None")
      check(doc.spec.publishNotReadyAddresses === true, `${name}: headless, publishNotReadyAddresses`);
    if (doc.kind === "Job" && doc.spec?.completionMode === "Indexed") {
      const env = doc.spec.template.spec.containers[0].env || [];
      const shards = env.find((e) => e.name === "SHARDS")?.value;
      check(String(doc.spec.completions) === shards, `${name}: completions = SHARDS (${shards})`);
    }
    if (doc.kind === "ConfigMap" && doc.data?.["kubernetes.xml"] !== undefined) {
      const want = fs.readFileSync(path.join(repo, "deploy/cyclonedds/kubernetes.xml"), "utf8");
      check(doc.data["kubernetes.xml"] === want,
        `${name}: kubernetes.xml equals deploy/cyclonedds/kubernetes.xml`);
    }
  }
}

if (podsMode) {
  const out = [];
  for (const { doc } of docs)
    if (doc.kind === "Job")
      for (const c of doc.spec.template.spec.containers)
        out.push({ job: doc.metadata.name, indexed: doc.spec.completionMode === "Indexed",
                   completions: doc.spec.completions, command: c.command, args: c.args,
                   env: (c.env || []).filter((e) => "value" in e),
                   mounts: c.volumeMounts || [] });
  for (const { doc } of docs)
    if (doc.kind === "ConfigMap" && doc.data?.["sweep.json"]) out.push({ spec: doc.data["sweep.json"] });
  console.log(JSON.stringify(out));
  process.exit(0);
}

check(docs.length > 0, `${docs.length} documents in ${files.length} files`);
for (const d of docs) await schemaCheck(d);
unknownFieldCheck();
rules();
console.log(fails ? `validate.mjs: ${fails} failed` : "validate.mjs: all passed");
process.exit(fails ? 1 : 0);
