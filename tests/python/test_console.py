"""The web console of `obtea serve` in headless Chromium (Debian `chromium` + `chromium-driver`,
driven by Selenium): a shareable link draws the planned tree; an instruction, a clarification
answered by clicking an option, stepping, toggling an atom and recovering, running to success.
The diagram's action nodes are checked against the API's own tree. Screenshots go to a
temporary folder; with UPDATE_SCREENSHOTS=1 they replace docs/console-*.png (so a plain test
run leaves the working tree clean).

scripts/test.sh installs Chromium and its driver with apt-get when they are missing (as root);
without them these tests are skipped with the reason printed.
"""

import json
import os
import shutil
import subprocess
import tempfile
import urllib.parse
import urllib.request
from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support import expected_conditions as EC
from selenium.webdriver.support.ui import WebDriverWait

from conftest import REPO, obtea_bin

DOCS = REPO / "docs"
SHOTS = DOCS if os.environ.get("UPDATE_SCREENSHOTS") == "1" else Path(tempfile.mkdtemp(prefix="obtea-console-"))
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")

pytestmark = pytest.mark.skipif(
    not (CHROMIUM and DRIVER),
    reason="Chromium or chromedriver not installed (scripts/test.sh installs Debian's chromium and chromium-driver as root)",
)


@pytest.fixture(scope="module")
def server():
    p = subprocess.Popen([str(obtea_bin()), "serve", "--bind", "127.0.0.1:0"], stdout=subprocess.PIPE, text=True)
    try:
        line = p.stdout.readline()
        assert "http://" in line, f"no URL printed: {line!r}"
        url = line.split("open ", 1)[1].split()[0].rstrip("/")
        yield url
    finally:
        p.terminate()
        p.wait(timeout=10)


@pytest.fixture(scope="module")
def browser():
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1440,900"):
        opts.add_argument(a)
    d = webdriver.Chrome(service=Service(DRIVER), options=opts)
    d.set_page_load_timeout(30)
    try:
        yield d
    finally:
        d.quit()


def api(url, path, body):
    req = urllib.request.Request(url + path, data=json.dumps(body).encode(), headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as r:
        return json.load(r)


def tree_actions(node):
    out = [node["name"]] if node["type"] == "action" else []
    for c in node.get("children", []):
        out += tree_actions(c)
    return out


def drawn_actions(d):
    return [g.get_attribute("data-label") for g in d.find_elements(By.CSS_SELECTOR, "#tree g.node.action")]


def wait(d, seconds=15):
    return WebDriverWait(d, seconds)


def test_a_shared_link_draws_the_planned_tree(server, browser):
    d = browser
    d.get(f"{server}/?scenario=cafe&goal=On(Coffee,Table1)")
    wait(d).until(lambda d: len(drawn_actions(d)) > 0)
    drawn = drawn_actions(d)
    for a in ("Make(Coffee)", "PickUp(Coffee)", "PutDown(Coffee,Table1)"):
        assert a in drawn, drawn
    plan = api(server, "/api/plan", {"scenario": "cafe", "goal": "On(Coffee,Table1)"})
    assert plan["cost"] == 57
    assert sorted(drawn) == sorted(tree_actions(plan["tree"]))
    # The diagram is SVG, with the four node kinds drawn distinctly.
    kinds = {g.get_attribute("data-kind") for g in d.find_elements(By.CSS_SELECTOR, "#tree g.node")}
    assert kinds == {"fallback", "sequence", "condition", "action"}
    assert "cost 57" in d.find_element(By.ID, "plan-info").text
    # Collapsing the root hides every other node; expanding brings them back.
    d.find_element(By.CSS_SELECTOR, '#tree g.node[data-id="0"]').click()
    assert len(d.find_elements(By.CSS_SELECTOR, "#tree g.node")) == 1
    d.find_element(By.ID, "expand").click()
    assert sorted(drawn_actions(d)) == sorted(drawn)
    d.save_screenshot(str(SHOTS / "console-tree.png"))


def test_instruction_clarification_step_toggle_and_run(server, browser):
    d = browser
    d.get(f"{server}/?scenario=cafe")
    wait(d).until(lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-ready") == "1")
    box = d.find_element(By.ID, "instruction")
    box.clear()
    box.send_keys("Bring a coffee to the table.")
    d.find_element(By.ID, "interpret").click()
    option = wait(d).until(EC.element_to_be_clickable((By.CSS_SELECTOR, '#clarification button[data-option="Table2"]')))
    assert "Which" in d.find_element(By.ID, "clarification").text
    d.save_screenshot(str(SHOTS / "console-clarification.png"))
    option.click()
    wait(d).until(EC.text_to_be_present_in_element((By.ID, "interpreted-goal"), "On(Coffee,Table2)"))
    wait(d).until(lambda d: "PutDown(Coffee,Table2)" in drawn_actions(d))
    plan = api(server, "/api/plan", {"scenario": "cafe", "goal": "On(Coffee,Table2)"})
    assert sorted(drawn_actions(d)) == sorted(tree_actions(plan["tree"]))

    # One step: the tree makes the coffee, and the ticked path ends at that action.
    d.find_element(By.ID, "step").click()
    taken = wait(d).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#tree g.node.action.taken"))
    assert taken[0].get_attribute("data-label") == "Make(Coffee)"
    assert d.find_elements(By.CSS_SELECTOR, "#tree path.edge.visited")
    # Someone takes the coffee away: the tree recovers by making another one.
    d.find_element(By.ID, "atom-filter").send_keys("Exists(Coffee)")
    toggle = d.find_element(By.CSS_SELECTOR, 'input[data-atom="Exists(Coffee)"]')
    assert toggle.is_selected()
    toggle.click()
    d.find_element(By.ID, "step").click()
    wait(d).until(EC.text_to_be_present_in_element((By.ID, "message"), "reacted"))
    taken = d.find_elements(By.CSS_SELECTOR, "#tree g.node.action.taken")
    assert taken[0].get_attribute("data-label") == "Make(Coffee)"
    log = d.find_element(By.ID, "log").text.splitlines()
    assert log[-3:] == [
        "Make(Coffee)",
        "world changed: Exists(Coffee) is now false — step to see the tree react",
        "Make(Coffee)",
    ], log
    d.find_element(By.ID, "atom-filter").send_keys(Keys.CONTROL + "a", Keys.DELETE)
    assert "tick 2: Running" in d.find_element(By.ID, "run-status").text
    d.save_screenshot(str(SHOTS / "console-recovery.png"))
    # Run to the goal.
    d.find_element(By.ID, "run").click()
    wait(d, 60).until(EC.presence_of_element_located((By.ID, "success")))
    log = d.find_element(By.ID, "log").text.splitlines()
    assert log[-2:] == ["PutDown(Coffee,Table2)", "tree returned Success"], log
    d.save_screenshot(str(SHOTS / "console-run.png"))


def test_a_virtualhome_size_tree_opens_folded_and_zooms(server, browser):
    d = browser
    goal = "IsIn_milk_microwave & IsClose_microwave & IsSwitchedOn_computer"
    plan = api(server, "/api/plan", {"scenario": "virtualhome", "goal": goal})
    assert plan["tree_size"]["nodes"] > 5000
    d.get(f"{server}/?scenario=virtualhome&goal={urllib.parse.quote(goal)}")
    count = "return document.querySelectorAll('#tree g.node').length"
    wait(d, 30).until(lambda d: d.execute_script(count) > 0)
    # Drawn folded: a few hundred nodes, the folded ones marked with what they hide.
    shown = d.execute_script(count)
    assert shown <= 400, shown
    folded = d.find_elements(By.CSS_SELECTOR, "#tree text.collapsed-mark")
    assert folded
    # Opening one folded sub-tree draws its children.
    d.execute_script("arguments[0].parentNode.dispatchEvent(new MouseEvent('click', {bubbles: true}))", folded[0])
    assert d.execute_script(count) > shown
    viewport = d.find_element(By.ID, "viewport")
    d.find_element(By.ID, "fit").click()
    fitted = viewport.get_attribute("transform")
    d.find_element(By.ID, "zoom-in").click()
    assert viewport.get_attribute("transform") != fitted
    d.find_element(By.ID, "fit").click()
    assert viewport.get_attribute("transform") == fitted
    d.save_screenshot(str(SHOTS / "console-virtualhome.png"))
