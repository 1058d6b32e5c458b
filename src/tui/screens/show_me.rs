//! "Show me" — the study's Task 1: the person puts each object of the room, one at a
//! time, where they would put it (↑↓ and Enter, or its number; `s` skips an object, ←
//! goes back to the one before, `f` finishes early, Esc leaves without saving), seeing
//! "n / N" as they go. The objects come in the order the room gives
//! ([`DemoRoom::in_order`]: the runtime asks first about what whereto is least sure of,
//! as `whereto demo next` lists them). At the end Enter stores what they showed as their
//! demonstration of the room (the app asks the runtime to) and the plan is made again
//! with it.

use super::component::{Action, Component, Context, KeyHelp, Screen};
use crate::scene::Scene;
use crate::tui::text::{sanitize_line, truncate};
use crossterm::event::{KeyCode, KeyEvent};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Margin, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, List, ListItem, ListState, Paragraph, Wrap};

/// Receptacles moved by PgUp / PgDn.
const PAGE: usize = 5;

/// The room as "Show me" presents it: names made safe to draw, ids to store.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoRoom {
    /// The scene as given (a reference id or a path), to plan it again.
    pub scene: String,
    pub scene_id: String,
    pub scene_name: String,
    pub object_ids: Vec<String>,
    pub objects: Vec<String>,
    /// Whether each object's name is plural ("the bananas go").
    pub plural: Vec<bool>,
    pub receptacle_ids: Vec<String>,
    pub receptacles: Vec<String>,
    /// Where the person's stored demonstrations put each object, if anywhere (where the
    /// choice starts).
    pub before: Vec<Option<usize>>,
    /// What to tell the person (a stored demonstration that no longer fits).
    pub notices: Vec<String>,
    /// Why the objects come in this order, when they are asked in `demo next`'s (then
    /// each answer asks the runtime for the order of the rest).
    pub order_note: Option<String>,
}

impl DemoRoom {
    /// The room of `scene` (loaded from `scene_arg`); `before` per object.
    pub fn new(scene_arg: &str, scene: &Scene, before: Vec<Option<usize>>) -> DemoRoom {
        let n_r = scene.n_receptacles();
        DemoRoom {
            scene: scene_arg.to_string(),
            scene_id: scene.id.clone(),
            scene_name: sanitize_line(&scene.name),
            object_ids: scene.objects.iter().map(|o| o.id.clone()).collect(),
            objects: scene
                .objects
                .iter()
                .map(|o| sanitize_line(&o.name))
                .collect(),
            plural: scene
                .objects
                .iter()
                .map(crate::explain::is_plural)
                .collect(),
            receptacle_ids: scene.receptacles.iter().map(|r| r.id.clone()).collect(),
            receptacles: scene
                .receptacles
                .iter()
                .map(|r| sanitize_line(&r.name))
                .collect(),
            before: (0..scene.n_objects())
                .map(|i| before.get(i).copied().flatten().filter(|&r| r < n_r))
                .collect(),
            notices: Vec::new(),
            order_note: None,
        }
    }

    /// The same room with its objects in `order` (object indices), saying why in `note`.
    /// Objects `order` leaves out follow in the room's order; an index out of range or
    /// given twice is ignored, so every object comes exactly once.
    pub fn in_order(mut self, order: &[usize], note: &str) -> DemoRoom {
        let n = self.objects.len();
        if [self.object_ids.len(), self.plural.len(), self.before.len()]
            .iter()
            .any(|&l| l != n)
        {
            return self;
        }
        let mut seen = vec![false; n];
        let mut perm: Vec<usize> = Vec::with_capacity(n);
        for i in order.iter().copied().chain(0..n) {
            if i < n && !seen[i] {
                seen[i] = true;
                perm.push(i);
            }
        }
        // The note even when the order is the room's own: it says what is asked first,
        // and that each answer asks again.
        self.order_note = Some(sanitize_line(note));
        if perm.iter().copied().eq(0..n) {
            return self;
        }
        fn pick<T: Clone>(v: &[T], perm: &[usize]) -> Vec<T> {
            perm.iter().filter_map(|&i| v.get(i).cloned()).collect()
        }
        self.object_ids = pick(&self.object_ids, &perm);
        self.objects = pick(&self.objects, &perm);
        self.plural = pick(&self.plural, &perm);
        self.before = pick(&self.before, &perm);
        self
    }
}

/// The "Show me" screen: the room, the object on show, the choices so far.
#[derive(Debug, Clone, Default)]
pub struct ShowMeScreen {
    room: Option<DemoRoom>,
    /// The object on show (`n` once every object had its turn).
    pos: usize,
    /// The receptacle chosen for each object (`None`: skipped or not yet).
    choices: Vec<Option<usize>>,
    /// Whether each object had its turn.
    seen: Vec<bool>,
    /// The receptacle highlighted.
    cursor: usize,
    /// A receptacle number being typed.
    digits: String,
    /// Where Esc (and storing) goes back to.
    back_to: Option<Screen>,
    status: Option<String>,
    /// Waiting for what to ask next after an answer (the objects still to come are
    /// being ranked): choices wait; Esc, ← and f do not.
    ranking: bool,
}

impl ShowMeScreen {
    /// Start with the room's first object; Esc goes back to `back_to`.
    pub fn open(room: DemoRoom, back_to: Screen) -> ShowMeScreen {
        let n = room.objects.len();
        let mut s = ShowMeScreen {
            status: room
                .notices
                .first()
                .cloned()
                .or_else(|| room.order_note.clone()),
            room: Some(room),
            pos: 0,
            choices: vec![None; n],
            seen: vec![false; n],
            cursor: 0,
            digits: String::new(),
            back_to: Some(back_to),
            ranking: false,
        };
        s.cursor = s.start_cursor(0);
        s
    }

    pub fn room(&self) -> Option<&DemoRoom> {
        self.room.as_ref()
    }
    /// Whether it waits for what to ask next.
    pub fn ranking(&self) -> bool {
        self.ranking
    }
    /// Wait (or stop waiting) for what to ask next.
    pub fn set_ranking(&mut self, on: bool) {
        self.ranking = on;
    }
    /// The object on show (the number of objects once all had their turn).
    pub fn pos(&self) -> usize {
        self.pos
    }
    /// The receptacle chosen for each object so far.
    pub fn choices(&self) -> &[Option<usize>] {
        &self.choices
    }
    /// The receptacle highlighted.
    pub fn cursor(&self) -> usize {
        self.cursor
    }
    /// Where Esc goes.
    pub fn back_to(&self) -> Screen {
        self.back_to.unwrap_or(Screen::Scenes)
    }
    /// Whether every object had its turn (the summary is on show).
    pub fn done(&self) -> bool {
        self.pos >= self.n_objects()
    }

    fn n_objects(&self) -> usize {
        self.room.as_ref().map_or(0, |r| r.objects.len())
    }
    fn n_receptacles(&self) -> usize {
        self.room.as_ref().map_or(0, |r| r.receptacles.len())
    }

    /// Where the highlight starts for object `i`: its choice, else where the stored
    /// demonstrations put it, else the top.
    fn start_cursor(&self, i: usize) -> usize {
        let before = self
            .room
            .as_ref()
            .and_then(|r| r.before.get(i).copied().flatten());
        self.choices
            .get(i)
            .copied()
            .flatten()
            .or(before)
            .unwrap_or(0)
    }

    fn goto(&mut self, pos: usize) {
        self.pos = pos.min(self.n_objects());
        self.digits.clear();
        if !self.done() {
            self.cursor = self.start_cursor(self.pos);
        }
    }

    fn choose(&mut self, r: Option<usize>) {
        if let (Some(c), Some(s)) = (self.choices.get_mut(self.pos), self.seen.get_mut(self.pos)) {
            *c = r;
            *s = true;
            self.status = None;
            self.goto(self.pos + 1);
        }
    }

    /// A digit of a receptacle number: chosen as soon as no longer number can follow.
    fn digit(&mut self, d: char) {
        self.digits.push(d);
        let n_r = self.n_receptacles();
        match self.digits.parse::<usize>() {
            Ok(n) if (1..=n_r).contains(&n) => {
                if n * 10 > n_r {
                    self.choose(Some(n - 1));
                } else {
                    self.cursor = n - 1;
                }
            }
            _ => {
                self.status = Some(format!(
                    "There is no receptacle {}: the numbers go from 1 to {n_r}.",
                    self.digits
                ));
                self.digits.clear();
            }
        }
    }

    /// The (object id, receptacle id) pairs chosen, in the order shown.
    fn placements(&self) -> Vec<(String, String)> {
        let Some(room) = &self.room else {
            return Vec::new();
        };
        self.choices
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                let r = (*c)?;
                Some((
                    room.object_ids.get(i)?.clone(),
                    room.receptacle_ids.get(r)?.clone(),
                ))
            })
            .collect()
    }

    fn finish(&mut self) -> Action {
        let placements = self.placements();
        let Some(room) = &self.room else {
            return Action::None;
        };
        if placements.is_empty() {
            self.status = Some(
                "Nothing was put anywhere, so there is nothing to store: ← goes back, Esc leaves."
                    .into(),
            );
            return Action::None;
        }
        Action::StoreDemo {
            scene: room.scene.clone(),
            placements,
        }
    }

    /// The objects not yet seen, from the one on show on, put in the order of `ids`
    /// (object ids; those it leaves out keep their order, after the rest). What was
    /// already seen stays where it is.
    pub fn reorder_rest(&mut self, ids: &[String]) {
        let Some(room) = self.room.as_mut() else {
            return;
        };
        let n = room.objects.len();
        if [
            room.object_ids.len(),
            room.plural.len(),
            room.before.len(),
            self.choices.len(),
            self.seen.len(),
        ]
        .iter()
        .any(|&l| l != n)
        {
            return;
        }
        let slots: Vec<usize> = (self.pos..n).filter(|&p| !self.seen[p]).collect();
        let rank = |p: &usize| {
            ids.iter()
                .position(|id| *id == room.object_ids[*p])
                .unwrap_or(usize::MAX)
        };
        let mut order = slots.clone();
        order.sort_by_key(rank);
        if order == slots {
            return;
        }
        fn permute<T: Clone>(v: &mut [T], slots: &[usize], order: &[usize]) {
            let taken: Vec<T> = order.iter().map(|&p| v[p].clone()).collect();
            for (&p, x) in slots.iter().zip(taken) {
                v[p] = x;
            }
        }
        permute(&mut room.object_ids, &slots, &order);
        permute(&mut room.objects, &slots, &order);
        permute(&mut room.plural, &slots, &order);
        permute(&mut room.before, &slots, &order);
        permute(&mut self.choices, &slots, &order);
        if !self.done() {
            self.cursor = self.start_cursor(self.pos);
        }
    }

    /// After a choice in `demo next`'s order: ask the runtime to order what is still to
    /// come by what was shown so far.
    fn answered(&mut self) -> Action {
        match &self.room {
            Some(room) if room.order_note.is_some() && !self.done() => {
                self.ranking = true;
                Action::ShowMeAnswered {
                    scene: room.scene.clone(),
                    placements: self.placements(),
                }
            }
            _ => Action::None,
        }
    }

    fn key_choosing(&mut self, key: KeyEvent) -> Action {
        // While what comes next is being ranked, the object on show may still change.
        if self.ranking
            && !matches!(
                key.code,
                KeyCode::Esc | KeyCode::Left | KeyCode::Backspace | KeyCode::Char('f')
            )
        {
            return Action::None;
        }
        let pos = self.pos;
        let action = self.key_choosing_at(key);
        if action == Action::None && self.pos > pos {
            return self.answered();
        }
        action
    }

    fn key_choosing_at(&mut self, key: KeyEvent) -> Action {
        let n_r = self.n_receptacles();
        match key.code {
            KeyCode::Up | KeyCode::Char('k') => self.cursor = self.cursor.saturating_sub(1),
            KeyCode::Down | KeyCode::Char('j') if self.cursor + 1 < n_r => self.cursor += 1,
            KeyCode::PageUp => self.cursor = self.cursor.saturating_sub(PAGE),
            KeyCode::PageDown => self.cursor = (self.cursor + PAGE).min(n_r.saturating_sub(1)),
            KeyCode::Home => self.cursor = 0,
            KeyCode::End => self.cursor = n_r.saturating_sub(1),
            KeyCode::Char(d) if d.is_ascii_digit() => self.digit(d),
            KeyCode::Enter => {
                let typed = self
                    .digits
                    .parse::<usize>()
                    .ok()
                    .filter(|n| (1..=n_r).contains(n));
                let r = typed.map_or(self.cursor, |n| n - 1);
                if r < n_r {
                    self.choose(Some(r));
                }
            }
            KeyCode::Char('s') | KeyCode::Char(' ') => self.choose(None),
            // Finish early: the objects not yet shown are left out of the demonstration.
            KeyCode::Char('f') => self.goto(self.n_objects()),
            KeyCode::Backspace if !self.digits.is_empty() => {
                self.digits.pop();
            }
            KeyCode::Left | KeyCode::Backspace => self.goto(self.pos.saturating_sub(1)),
            KeyCode::Esc => return Action::Goto(self.back_to()),
            _ => {}
        }
        Action::None
    }

    fn key_done(&mut self, key: KeyEvent) -> Action {
        match key.code {
            KeyCode::Enter => return self.finish(),
            KeyCode::Left | KeyCode::Backspace => self.goto(self.pos.saturating_sub(1)),
            KeyCode::Esc => return Action::Goto(self.back_to()),
            _ => {}
        }
        Action::None
    }

    /// "apples → fridge interior", "bananas: skipped", or the object alone (not yet).
    fn so_far_line(&self, room: &DemoRoom, i: usize, width: usize) -> Line<'static> {
        let name = room.objects.get(i).cloned().unwrap_or_default();
        let text = match (
            self.seen.get(i).copied().unwrap_or(false),
            self.choices.get(i),
        ) {
            (true, Some(Some(r))) => format!(
                "{name} → {}",
                room.receptacles.get(*r).map_or("?", String::as_str)
            ),
            (true, _) => format!("{name}: skipped"),
            (false, _) => name,
        };
        Line::from(truncate(&text, width))
    }
}

impl Component for ShowMeScreen {
    fn on_key(&mut self, key: KeyEvent, _cx: &Context) -> Action {
        if self.room.is_none() {
            return Action::Goto(self.back_to());
        }
        if self.done() {
            self.key_done(key)
        } else {
            self.key_choosing(key)
        }
    }

    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context) {
        let theme = cx.theme;
        let Some(room) = &self.room else {
            return;
        };
        let n = room.objects.len();
        let [head, ask, main, keys, foot] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Length(2),
            Constraint::Min(3),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(area);
        let progress = format!("{} / {n}", (self.pos + 1).min(n));
        let title_w = (head.width as usize).saturating_sub(progress.chars().count() + 2);
        let title = truncate(
            &format!(" Show me where things go: {}", room.scene_name),
            title_w,
        );
        let gap = (head.width as usize)
            .saturating_sub(title.chars().count() + progress.chars().count() + 1);
        f.render_widget(
            Paragraph::new(Line::from(vec![
                Span::styled(title, theme.accent()),
                Span::raw(" ".repeat(gap)),
                Span::styled(progress, theme.accent()),
            ])),
            head,
        );
        let question = if self.done() {
            let placed = self.choices.iter().flatten().count();
            format!(
                "Done: {placed} of {n} put somewhere, {} skipped. Enter stores this as your demonstration of the {} and plans again.",
                n - placed,
                room.scene_name
            )
        } else if self.ranking {
            "Choosing what to ask next…".to_string()
        } else {
            let object = room.objects.get(self.pos).map_or("", String::as_str);
            let verb = if room.plural.get(self.pos).copied().unwrap_or(false) {
                "do"
            } else {
                "does"
            };
            format!("Where {verb} the {object} go?")
        };
        f.render_widget(
            Paragraph::new(question).wrap(Wrap { trim: true }),
            ask.inner(Margin::new(1, 0)),
        );

        let right_w = (main.width * 45 / 100).clamp(20, 44);
        let [left, right] =
            Layout::horizontal([Constraint::Min(20), Constraint::Length(right_w)]).areas(main);
        // The receptacles (dimmed on the summary).
        let inner_w = left.width.saturating_sub(4) as usize;
        let before = room.before.get(self.pos).copied().flatten();
        let items: Vec<ListItem> = room
            .receptacles
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let mark = if Some(k) == before { " (before)" } else { "" };
                ListItem::new(truncate(&format!("{:>2} {name}{mark}", k + 1), inner_w))
            })
            .collect();
        let mut state = ListState::default();
        if !self.done() && !room.receptacles.is_empty() {
            state.select(Some(self.cursor.min(room.receptacles.len() - 1)));
        }
        let list_style = if self.done() {
            theme.dim()
        } else {
            Style::new()
        };
        f.render_stateful_widget(
            List::new(items)
                .style(list_style)
                .block(
                    Block::default()
                        .borders(Borders::ALL)
                        .border_style(if self.done() {
                            Style::new()
                        } else {
                            theme.focused_border()
                        })
                        .title(" Put it in / on "),
                )
                .highlight_style(theme.selected())
                .highlight_symbol("▸ "),
            left,
            &mut state,
        );
        // What was shown so far; the object on show is selected.
        let w = right.width.saturating_sub(4) as usize;
        let lines: Vec<ListItem> = (0..n)
            .map(|i| ListItem::new(self.so_far_line(room, i, w)))
            .collect();
        let mut so_far = ListState::default();
        if n > 0 {
            so_far.select(Some(self.pos.min(n - 1)));
        }
        f.render_stateful_widget(
            List::new(lines)
                .block(Block::default().borders(Borders::ALL).title(" So far "))
                .highlight_style(if self.done() {
                    Style::new()
                } else {
                    theme.accent()
                })
                .highlight_symbol(if self.done() { "  " } else { "▸ " }),
            right,
            &mut so_far,
        );
        let key_line = if self.done() {
            " Enter: store and plan again   ←: back   Esc: leave without saving".to_string()
        } else {
            format!(
                " Enter or 1–{}: put it there   s: skip   f: finish   ←: back   Esc: discard",
                room.receptacles.len().max(1)
            )
        };
        f.render_widget(
            Paragraph::new(Span::styled(
                truncate(&key_line, keys.width as usize),
                theme.dim(),
            )),
            keys,
        );
        let footer = if !self.digits.is_empty() {
            format!(" number: {}_  (Enter)", self.digits)
        } else {
            self.status.clone().unwrap_or_default()
        };
        f.render_widget(
            Paragraph::new(truncate(
                &format!(" {}", footer.trim_start()),
                foot.width as usize,
            )),
            foot,
        );
    }

    fn help(&self) -> Vec<KeyHelp> {
        if self.done() {
            vec![("Enter", "store & plan"), ("←", "back"), ("Esc", "discard")]
        } else {
            vec![
                ("↑↓", "choose"),
                ("Enter", "put here"),
                ("0-9", "number"),
                ("s", "skip"),
                ("f", "finish"),
                ("←", "back"),
                ("Esc", "discard"),
            ]
        }
    }

    fn title(&self) -> &'static str {
        "show me"
    }

    fn status(&self) -> Option<&str> {
        self.status.as_deref()
    }
}

#[cfg(test)]
mod tests;
