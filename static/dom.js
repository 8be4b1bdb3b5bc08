// Small DOM helpers shared by the views.

/** `h("p", {class: "x"}, "text", child)`: an element with attributes and children. */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [name, value] of Object.entries(attrs)) {
    if (value === null || value === undefined || value === false) continue;
    if (name === "dataset") Object.assign(el.dataset, value);
    else el.setAttribute(name, value === true ? "" : String(value));
  }
  for (const child of children.flat()) {
    if (child === null || child === undefined || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

export const $ = (selector, root = document) => root.querySelector(selector);

/** Shows one problem (from format.explainProblem) in a container, or hides it with `null`. */
export function showProblem(container, explained) {
  container.replaceChildren();
  if (!explained) {
    container.hidden = true;
    return;
  }
  container.append(h("p", { class: "problem-title" }, explained.title));
  for (const line of explained.lines) container.append(h("p", {}, line));
  // The service's stable reason code: what to quote to an administrator, or look up in the API docs.
  if (explained.code) container.append(h("p", { class: "problem-code" }, "Reason code: ", h("code", {}, explained.code)));
  container.hidden = false;
}

export const sleep = (ms, signal) =>
  new Promise((resolve, reject) => {
    const timer = setTimeout(resolve, ms);
    signal?.addEventListener("abort", () => {
      clearTimeout(timer);
      reject(new DOMException("Aborted", "AbortError"));
    }, { once: true });
  });

/** Saves `blob` under `fileName` through a temporary <a download> (the object URL is released after). */
export function saveBlob(blob, fileName) {
  const url = URL.createObjectURL(blob);
  const a = h("a", { href: url, download: fileName, hidden: true });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
}
