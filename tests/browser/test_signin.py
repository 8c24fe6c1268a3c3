"""Sign-in with a token; what a role may not do is not offered."""

from __future__ import annotations


def test_a_wrong_token_is_refused_at_the_field(console) -> None:
    page = console.page
    page.goto("/")
    console.wait_ready("signin")
    # nothing but the sign-in is offered before signing in
    assert page.locator("#nav").is_hidden()
    page.fill("#token", "not-a-token")
    page.click("#signin-form button[type=submit]")
    error = page.locator(".field:has(#token) .field-error")
    error.wait_for()
    assert "not valid" in error.inner_text()
    assert page.get_attribute("#token", "aria-invalid") == "true"
    console.shot("signin-refused")


def test_a_viewer_is_not_offered_computations(console, paper_table_id: int) -> None:
    page = console.page
    console.sign_in("viewer")
    page.wait_for_selector("#layer-grid")
    assert page.locator("#compute").count() == 0
    assert "may read settings but not compute" in page.inner_text("#wind-form")
    page.click("#source button[data-source='sounding']")
    assert page.locator("#upload-sounding").count() == 0
    console.shot("countdown-viewer")
    page.click("#sign-out")
    console.wait_ready("signin")
    console.shot("signin")


def test_an_admin_creates_a_token_that_signs_in(console) -> None:
    page = console.page
    console.sign_in("admin")
    page.click("#nav a[data-page='tokens']")
    console.wait_ready("tokens")
    page.fill("#token-name", "night-shift")
    page.select_option("#token-role", "operator")
    page.click("#token-form button[type=submit]")
    token = page.locator("#new-token").inner_text()
    page.wait_for_selector("#token-list tr[data-name='night-shift']")
    console.shot("tokens")
    # a bad name is refused at its field
    page.fill("#token-name", "no spaces please")
    page.click("#token-form button[type=submit]")
    name_error = page.locator(".field:has(#token-name) .field-error")
    name_error.wait_for()
    assert "name" in name_error.inner_text() or "pattern" in name_error.inner_text()
    page.click("#sign-out")
    page.fill("#token", token)
    page.click("#signin-form button[type=submit]")
    console.wait_ready("countdown")
    assert page.inner_text("#who-name") == "night-shift"
    # an operator is not offered the tokens page
    assert page.locator("#nav a[data-page='tokens']").is_hidden()
