"""hormodular.evolve.service: the evolve HTTP service around the engine.

Rooms: :mod:`~hormodular.evolve.service.app` (FastAPI routes and lifespan),
:mod:`~hormodular.evolve.service.schemas` (request/response models),
:mod:`~hormodular.evolve.service.scheduler` (claims queued runs, steps them on a shared
:class:`~hormodular.evolve.executor.Executor`), :mod:`~hormodular.evolve.service.store` (the
:class:`RunStore` interface) with :mod:`~hormodular.evolve.service.sqlstore` (SQLite,
PostgreSQL), and :mod:`~hormodular.evolve.service.cli` (``hormodular evolve serve``).

Nothing is imported here: ``hormodular evolve --help`` must not pay for FastAPI and SQLAlchemy.
"""
