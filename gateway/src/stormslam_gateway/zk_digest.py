"""The ZooKeeper digest credentials that protect the gateway registry (docs/gateway-protocol.md,
"Discovery"): `USER:PASSWORD`, from the environment variable STORMSLAM_ZK_DIGEST or from the file
that STORMSLAM_ZK_DIGEST_FILE names (a mounted secret) — never from the command line, which other
users of the machine can read, and never logged. The topology reads the same two variables."""

import os
from dataclasses import dataclass, field

from kazoo.security import READ_ACL_UNSAFE, make_digest_acl

from .errors import GatewayError

ENV = "STORMSLAM_ZK_DIGEST"
FILE_ENV = "STORMSLAM_ZK_DIGEST_FILE"


@dataclass(frozen=True)
class Digest:
    user: str
    password: str = field(repr=False)

    def auth_data(self) -> list[tuple[str, str]]:
        """kazoo's `auth_data`: sent again on every (re)connection."""
        return [("digest", f"{self.user}:{self.password}")]

    def acl(self) -> list:
        """Everything for these credentials, reading for anyone: a client without them can find
        the gateways but not register, change or delete one (CREATE and DELETE of a record are
        permissions on its parent, which carries this ACL too)."""
        return [make_digest_acl(self.user, self.password, all=True), *READ_ACL_UNSAFE]

    def owns(self, acl: list) -> bool:
        """Whether `acl` (as an authenticated client reads it) is this ACL, in any order."""
        return set(acl) == set(self.acl())


def from_environment(environ=os.environ) -> Digest | None:
    """The configured credentials, or None (no ACL: the registry is open, as without them). A
    blank variable counts as unset; a malformed value is a GatewayError that does not show it."""
    value, source = environ.get(ENV, ""), ENV
    path = environ.get(FILE_ENV, "")
    if value.strip() and path.strip():
        raise GatewayError(f"both {ENV} and {FILE_ENV} are set: set one")
    if path.strip():
        try:
            with open(path, encoding="utf-8") as f:
                value = f.read()
        except (OSError, UnicodeDecodeError) as e:
            raise GatewayError(f"{FILE_ENV}: cannot read {path}: {type(e).__name__}") from None
        value, source = value.strip("\r\n"), f"{FILE_ENV} ({path})"
    if not value.strip():
        if path.strip():
            raise GatewayError(f"{source} is empty: it must hold USER:PASSWORD")
        return None
    user, colon, password = value.partition(":")
    if not colon or not user or not password or any(c.isspace() for c in user) or "\n" in password:
        raise GatewayError(f"{source} is not USER:PASSWORD (a user name without blanks or ':', "
                           "a colon, a non-empty password on one line)")
    return Digest(user, password)
