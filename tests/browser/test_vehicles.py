"""The Vehicles page: list, one vehicle with its tables plotted, a new version with its errors."""

from __future__ import annotations


def test_vehicle_list_and_view(console) -> None:
    console.sign_in("viewer")
    console.open("vehicles", "vehicles")
    rows = console.page.locator("#vehicle-list tbody tr")
    assert rows.count() >= 1
    assert "testrocket" in console.page.inner_text("#vehicle-list")
    console.shot("vehicles-list")
    console.page.click("#vehicle-list a:text('testrocket')")
    console.wait_ready("vehicles")
    for chart in ("cn", "ca", "xcp", "cmq", "mass", "thrust", "cg", "inertia"):
        console.page.wait_for_selector(f"#chart-{chart}[data-drawn='true']")
    facts = console.page.inner_text("#vehicle-facts")
    assert "rail" in facts and "m²" in facts
    # a viewer is not offered what only engineers may do
    assert console.page.locator("#upload-panel").count() == 0
    console.shot("vehicle-view")
