// Inserting the server's SVG plots inline: parsed as XML, stripped of anything active, scaled to fit.

const SVG_NS = "http://www.w3.org/2000/svg";

function strip(node) {
  for (const el of [...node.querySelectorAll("script, foreignObject")]) el.remove();
  for (const el of [node, ...node.querySelectorAll("*")]) {
    for (const attr of [...el.attributes]) {
      const name = attr.name.toLowerCase();
      const value = attr.value.trim().toLowerCase();
      if (name.startsWith("on")) el.removeAttribute(attr.name);
      else if ((name === "href" || name === "xlink:href") && value.startsWith("javascript:")) el.removeAttribute(attr.name);
    }
  }
}

/** Replaces `container`'s children with the SVG in `text`; throws when it is not an SVG document. */
export function insertSvg(container, text, label) {
  const doc = new DOMParser().parseFromString(text, "image/svg+xml");
  const root = doc.documentElement;
  if (doc.querySelector("parsererror") || root.namespaceURI !== SVG_NS || root.localName !== "svg") {
    throw new Error("The server's plot was not a valid SVG image.");
  }
  strip(root);
  const width = parseFloat(root.getAttribute("width"));
  const height = parseFloat(root.getAttribute("height"));
  if (!root.hasAttribute("viewBox") && width > 0 && height > 0) {
    root.setAttribute("viewBox", `0 0 ${width} ${height}`);
  }
  root.removeAttribute("width");
  root.removeAttribute("height");
  root.setAttribute("preserveAspectRatio", "xMidYMid meet");
  root.setAttribute("role", "img");
  root.setAttribute("aria-label", label);
  container.replaceChildren(document.importNode(root, true));
}
