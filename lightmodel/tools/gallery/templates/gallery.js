// The gallery page's two interactions; the page works without them (links open the images).
// Before/after: each slider moves the split between VTK's image (left) and lightmodel's (right).
document.querySelectorAll(".compare").forEach(function (box) {
  var frame = box.querySelector(".frame");
  var range = box.querySelector("input[type=range]");
  function move() { frame.style.setProperty("--pos", range.value + "%"); }
  range.addEventListener("input", move);
  move();
});
// Click to enlarge: a panel's image opens in a dialog at up to the window's size; a click or Esc closes it.
(function () {
  var dialog = document.getElementById("zoom");
  if (!dialog) { return; }
  var img = dialog.querySelector("img");
  var caption = dialog.querySelector("p");
  document.addEventListener("click", function (event) {
    var link = event.target.closest("a.zoom");
    if (!link) { return; }
    event.preventDefault();
    img.src = link.getAttribute("href");
    img.alt = link.dataset.caption || "";
    caption.textContent = link.dataset.caption || "";
    dialog.showModal();
  });
  dialog.addEventListener("click", function () { dialog.close(); });
})();
