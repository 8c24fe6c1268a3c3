"""The Vehicles page: list, one vehicle with its tables plotted, a new version with its errors."""

from __future__ import annotations

from pathlib import Path

import yaml

TEST_VEHICLE = Path(__file__).resolve().parents[2] / "tests" / "data" / "test_rocket.yaml"


def test_vehicle_list_and_view(console) -> None:
    console.sign_in("viewer")
    console.open("vehicles", "vehicles")
    rows = console.page.locator("#vehicle-list tbody tr")
    assert rows.count() >= 1
    assert "testrocket" in console.page.inner_text("#vehicle-list")
    console.shot("vehicles-list")
    console.page.click("#vehicle-list a:text('testrocket')")
    console.wait_ready("vehicles")
    for chart in ("cn", "ca", "xcp", "cmq", "mass", "thrust", "cg", "inertia", "design-shape"):
        console.page.wait_for_selector(f"#chart-{chart}[data-drawn='true']")
    facts = console.page.inner_text("#vehicle-facts")
    assert "rail" in facts and "m²" in facts
    # a viewer is not offered what only engineers may do
    assert console.page.locator("#upload-panel").count() == 0
    console.shot("vehicle-view")


def test_new_version_errors_at_their_fields(console) -> None:
    """An engineer edits the vehicle as a new one; the service's problems show at the fields they
    name and nothing is stored; corrected, it is stored."""
    page = console.page
    console.sign_in("engineer")
    console.open("vehicles/testrocket", "vehicles")
    page.wait_for_selector("#upload-panel")
    page.fill("[data-field='name']", "testrocket-edit")
    # a word where a number belongs: the schema check names the list entry
    page.fill("[data-field='stages.0.mass']", "580, 536.9952, 536.3115, 420.1323, heavy")
    page.click("#store-version")
    page.wait_for_selector("#not-stored")
    mass_error = page.locator("[data-field='stages.0.mass'] ~ .field-error")
    assert mass_error.count() == 1
    assert "heavy" in mass_error.inner_text() and "number" in mass_error.inner_text()
    assert page.get_attribute("[data-field='stages.0.mass']", "aria-invalid") == "true"

    # a negative area: the physical check names the field
    page.fill("[data-field='stages.0.mass']", "580, 536.9952, 536.3115, 420.1323, 420")
    page.fill("[data-field='reference_area']", "-0.07")
    page.click("#store-version")
    page.wait_for_selector("#not-stored")
    area_error = page.locator("[data-field='reference_area'] ~ .field-error")
    assert area_error.count() == 1
    assert "greater than 0" in area_error.inner_text()
    assert page.locator("[data-field='stages.0.mass'] ~ .field-error").count() == 0
    console.shot("vehicle-upload-errors")
    with console.service.client("viewer") as client:
        assert client.get("/api/vehicles/testrocket-edit").status_code == 404

    page.fill("[data-field='reference_area']", "0.0707")
    page.click("#store-version")
    page.wait_for_selector("#stored, #not-stored")
    console.shot("vehicle-upload-stored")
    assert "testrocket-edit version 1" in page.inner_text("#stored")
    assert page.locator(".field-error").count() == 0
    with console.service.client("viewer") as client:
        stored = client.get("/api/vehicles/testrocket-edit").json()
    assert stored["definition"]["reference_area"] == 0.0707


def test_a_yaml_file_with_problems_is_refused_by_field(console, tmp_path) -> None:
    document = yaml.safe_load(TEST_VEHICLE.read_text())
    document["name"] = "yamlrocket"
    document["launcher"]["rail_length"] = -3
    path = tmp_path / "yamlrocket.yaml"
    path.write_text(yaml.safe_dump(document))
    page = console.page
    console.sign_in("engineer")
    console.open("vehicles", "vehicles")
    page.set_input_files("#vehicle-file", str(path))
    page.click("#upload-file")
    page.wait_for_selector("#not-stored")
    listed = page.inner_text("#vehicle-errors")
    assert "launcher.rail_length" in listed and "-3" in listed
    with console.service.client("viewer") as client:
        assert client.get("/api/vehicles/yamlrocket").status_code == 404
    console.shot("vehicle-yaml-refused")
