"""Imports every domain's tables so that Base.metadata is complete (for Alembic and the tests)."""

from .accounts import models as accounts_models  # noqa: F401
from .approvals import models as approvals_models  # noqa: F401
from .audit import models as audit_models  # noqa: F401
from .db import Base
from .events import models as events_models  # noqa: F401
from .forecasts import models as forecasts_models  # noqa: F401
from .recordings import models as recordings_models  # noqa: F401
from .vessels import models as vessels_models  # noqa: F401

metadata = Base.metadata
