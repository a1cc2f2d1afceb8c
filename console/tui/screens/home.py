"""Home: every registered scenario, what it does, its paper; what is installed."""

from __future__ import annotations

from rich.text import Text
from textual import work
from textual.app import ComposeResult
from textual.binding import Binding
from textual.screen import Screen
from textual.widgets import Footer, Header, OptionList, Static
from textual.widgets.option_list import Option

from console.tui.catalog import COMPONENTS, Entry, component_names, describe


def entry_prompt(entry: Entry) -> Text:
    text = Text()
    text.append(entry.name, style="bold")
    if entry.scenario is None:
        text.append(f"  {entry.error or 'loading…'}", style="red" if entry.error else "dim")
        return text
    s = entry.scenario
    text.append(f"  {s.title}\n")
    text.append(f"  {s.summary}\n", style="")
    text.append(f"  paper: {s.paper}", style="dim italic")
    return text


class HomeScreen(Screen):
    """The first screen: pick a scenario (Enter) or open the past runs."""

    BINDINGS = [
        Binding("enter", "configure", "Configure", show=True, priority=False),
        Binding("r", "app.open_runs", "Runs"),
        Binding("p", "app.open_play", "Play RPS"),
        Binding("t", "app.open_teach", "Teach"),
    ]

    def compose(self) -> ComposeResult:
        yield Header()
        yield Static("Scenarios — Enter to configure and run one", classes="heading")
        names = self.app.registry.names()
        yield OptionList(*(Option(entry_prompt(Entry(n)), id=n) for n in names),
                         id="scenarios")
        yield Static("", id="installed")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#installed", Static).update("checking engines, robots, recognizers…")
        self.load_details()

    @work(thread=True, exclusive=True, group="home")
    def load_details(self) -> None:
        """Import scenarios and components off the UI thread (torch takes seconds)."""
        for name in self.app.registry.names():
            entry = describe(self.app.registry, name)
            self.app.call_from_thread(self._show_entry, entry)
        lines = [f"{package}: {component_names(package)}" for package in COMPONENTS]
        self.app.call_from_thread(self._show_installed, "   ".join(lines))

    def _show_entry(self, entry: Entry) -> None:
        self.app.entries[entry.name] = entry
        options = self.query_one("#scenarios", OptionList)
        options.replace_option_prompt(entry.name, entry_prompt(entry))

    def _show_installed(self, text: str) -> None:
        self.query_one("#installed", Static).update(Text(text, style="dim"))

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.app.open_configure(event.option.id)

    def action_configure(self) -> None:
        options = self.query_one("#scenarios", OptionList)
        if options.highlighted is not None:
            self.app.open_configure(options.get_option_at_index(options.highlighted).id)
