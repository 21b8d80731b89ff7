// The parameter controls, built from the wasm module's catalog: each noise's default
// parameters (the sidecar's `noise` object of `wangnoise generate NAME`) become inputs, so a
// parameter the core gains shows up here without a change to the page.

const el = (tag, attrs = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "text") e.textContent = v; else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
};

function field(label, input) {
  return el("label", {}, el("span", { text: label }), input);
}

function select(id, options, value) {
  const s = el("select", { id });
  for (const o of options) {
    s.append(el("option", { value: o, text: o }));
  }
  s.value = value;
  return s;
}

function number(id, value, attrs = {}) {
  return el("input", { id, type: "number", value: String(value), ...attrs });
}

// The noise-parameter inputs of `kind` with `params` (defaults or the current values).
export function noiseParams(container, catalog, kind, params) {
  container.replaceChildren();
  for (const [key, value] of Object.entries(params)) {
    if (key === "kind" || key === "fractal") continue;
    const id = `p-${key}`;
    let input;
    if (catalog.choices[key]) {
      input = select(id, catalog.choices[key], value);
    } else if (typeof value === "boolean") {
      input = el("input", { id, type: "checkbox" });
      input.checked = value;
    } else {
      // null: derived by the core (Gabor's bandwidth `a` from the cell size).
      input = number(id, value === null ? "" : value, { step: "any", placeholder: value === null ? "derived" : "" });
    }
    input.dataset.param = key;
    input.dataset.kind = value === null ? "optional" : typeof value;
    container.append(field(key, input));
  }
}

// The noise object the core reads, from the inputs.
export function readNoise(container, kind, fractal) {
  const noise = { kind };
  for (const input of container.querySelectorAll("[data-param]")) {
    const key = input.dataset.param;
    if (input.type === "checkbox") noise[key] = input.checked;
    else if (input.tagName === "SELECT") noise[key] = input.value;
    else if (input.dataset.kind === "optional" && input.value === "") noise[key] = null;
    else noise[key] = Number(input.value);
  }
  noise.fractal = fractal;
  return noise;
}

export { el, field, select, number };
