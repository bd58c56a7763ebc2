"""Writers that finish their file before a fault of what they read is raised."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Generic, TypeVar

T = TypeVar("T")


class UpToFault(Generic[T]):
    """The items of `items` up to the first that raises (a cut or corrupt log): the
    exception is kept in ``fault``, and `raise_fault` raises it again once the caller
    has finished its file with every item before it."""

    def __init__(self, items: Iterable[T]) -> None:
        self._items = iter(items)
        self.fault: Exception | None = None

    def __iter__(self) -> Iterator[T]:
        while True:
            try:
                item = next(self._items)
            except StopIteration:
                return
            except Exception as e:  # noqa: BLE001 (raised again by raise_fault)
                self.fault = e
                return
            yield item

    def raise_fault(self) -> None:
        """Raise the exception that ended the items, if one did."""
        if self.fault is not None:
            raise self.fault
