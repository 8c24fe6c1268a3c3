"""Tokens: admin-only creation (shown once), listing without secrets, revocation."""

from __future__ import annotations

from typing import Any


def test_create_use_and_revoke_a_token(api: Any) -> None:
    r = api.post("/api/tokens", json={"name": "range-officer", "role": "operator"})
    assert r.status_code == 201
    created = r.json()
    assert created["role"] == "operator" and created["token"].startswith("wc_")
    bearer = {"Authorization": f"Bearer {created['token']}"}
    assert api.client.get("/api/me", headers=bearer).json() == {"name": "range-officer", "role": "operator"}
    listed = api.get("/api/tokens").json()
    assert "token" not in listed[0] and any(t["name"] == "range-officer" for t in listed)
    assert not any(created["token"] in str(t) for t in listed)
    r = api.delete(f"/api/tokens/{created['id']}")
    assert r.status_code == 200 and r.json()["revoked_at"] is not None
    r = api.client.get("/api/me", headers=bearer)
    assert r.status_code == 401 and r.json()["detail"] == "unknown or revoked token"
    assert api.delete(f"/api/tokens/{created['id']}").status_code == 409


def test_duplicate_name_is_a_conflict(api: Any) -> None:
    assert api.post("/api/tokens", json={"name": "dup", "role": "viewer"}).status_code == 201
    r = api.post("/api/tokens", json={"name": "dup", "role": "viewer"})
    assert r.status_code == 409 and "dup" in r.json()["detail"]


def test_bad_role_and_name_are_422_naming_the_field(api: Any) -> None:
    r = api.post("/api/tokens", json={"name": "x", "role": "superuser"})
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "role"
    r = api.post("/api/tokens", json={"name": "has space", "role": "viewer"})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "name"


def test_revoking_ones_own_token_is_refused_and_unknown_ids_are_404(api: Any) -> None:
    own = next(t for t in api.get("/api/tokens").json() if t["name"] == "admin")
    assert api.delete(f"/api/tokens/{own['id']}").status_code == 409
    assert api.delete("/api/tokens/9999").status_code == 404


def test_missing_and_malformed_tokens_are_401_with_a_challenge(api: Any) -> None:
    r = api.get("/api/vehicles", role=None)
    assert r.status_code == 401 and r.headers["www-authenticate"] == "Bearer"
    assert "Authorization: Bearer" in r.json()["detail"]
    r = api.get("/api/vehicles", role=None, headers={"Authorization": "Basic dXNlcjpwdw=="})
    assert r.status_code == 401
    r = api.get("/api/vehicles", role=None, headers={"Authorization": "Bearer nonsense"})
    assert r.status_code == 401
