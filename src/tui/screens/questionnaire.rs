//! The questionnaire: one statement per screen, the five labelled answers. Each answer
//! is stored the moment it is given; ← goes back to change one.

use super::component::{Action, Component, Context, KeyHelp};
use crate::questionnaire::{self, Answers, ITEMS, Item, LIKERT, N_ITEMS};
use crossterm::event::{KeyCode, KeyEvent};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, LineGauge, Paragraph, Wrap};

/// The questionnaire screen: the person's order of the statements, their answers and
/// the statement on show.
#[derive(Debug, Clone)]
pub struct QuestionnaireScreen {
    order: [usize; N_ITEMS],
    answers: Answers,
    pos: usize,
}

impl Default for QuestionnaireScreen {
    fn default() -> Self {
        QuestionnaireScreen {
            order: std::array::from_fn(|i| i),
            answers: Answers::new(),
            pos: 0,
        }
    }
}

impl QuestionnaireScreen {
    /// The questionnaire of `name` (their seeded order) with the answers stored so far,
    /// on the first unanswered statement — or on the last one when `complete`.
    pub fn for_person(name: &str, answers: Answers, complete: bool) -> QuestionnaireScreen {
        let order = questionnaire::order_for(name, None);
        let pos = if complete {
            N_ITEMS - 1
        } else {
            answers.first_unanswered(&order).unwrap_or(0)
        };
        QuestionnaireScreen {
            order,
            answers,
            pos,
        }
    }

    /// Show the last statement (coming back from the profile).
    pub fn review(&mut self) {
        self.pos = N_ITEMS - 1;
    }

    /// The order the statements are shown in (indices into [`ITEMS`]).
    pub fn order(&self) -> [usize; N_ITEMS] {
        self.order
    }

    pub fn answers(&self) -> &Answers {
        &self.answers
    }

    /// Position within [`Self::order`] of the statement on show.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// The statement on show.
    pub fn item(&self) -> &'static Item {
        &ITEMS[self.order[self.pos.min(N_ITEMS - 1)]]
    }
}

impl Component for QuestionnaireScreen {
    fn on_key(&mut self, key: KeyEvent, cx: &Context) -> Action {
        match key.code {
            KeyCode::Char(c @ '1'..='5') => {
                let value = c as u8 - b'0';
                let item = self.item().id;
                if self.answers.set(item, value).is_err() || cx.user.is_none() {
                    return Action::None;
                }
                // Next: the first unanswered statement after this one (wrapping).
                let next = (1..N_ITEMS)
                    .map(|d| (self.pos + d) % N_ITEMS)
                    .find(|&p| self.answers.get(ITEMS[self.order[p]].id).is_none());
                if let Some(p) = next {
                    self.pos = p;
                }
                return Action::Answer {
                    item,
                    value,
                    done: next.is_none(),
                };
            }
            KeyCode::Left | KeyCode::Backspace => self.pos = self.pos.saturating_sub(1),
            KeyCode::Right | KeyCode::Enter if self.answers.get(self.item().id).is_some() => {
                if self.answers.complete()
                    && (key.code == KeyCode::Enter || self.pos + 1 == N_ITEMS)
                {
                    return Action::Goto(super::Screen::Profile);
                } else if self.pos + 1 < N_ITEMS {
                    self.pos += 1;
                }
            }
            KeyCode::Tab if !self.answers.complete() => return Action::SkipQuestionnaire,
            KeyCode::Char('q') => return Action::Quit,
            _ => {}
        }
        Action::None
    }

    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context) {
        let theme = cx.theme;
        let [head, gauge, _, statement, choices, foot] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(5),
            Constraint::Length(7),
            Constraint::Min(0),
        ])
        .areas(area);
        let answered = self.answers.answered();
        f.render_widget(
            Paragraph::new(Line::from(vec![
                Span::styled(
                    format!("Statement {} / {N_ITEMS}", self.pos + 1),
                    theme.accent(),
                ),
                Span::raw(format!("   ({answered} answered, each saved at once)")),
            ])),
            head,
        );
        f.render_widget(
            LineGauge::default()
                .filled_style(theme.accent())
                .ratio(answered as f64 / N_ITEMS as f64)
                .label(""),
            gauge,
        );
        let item = self.item();
        f.render_widget(
            Paragraph::new(Line::from(Span::styled(
                format!("“{}”", item.text),
                theme.accent(),
            )))
            .wrap(Wrap { trim: true })
            .block(
                Block::default()
                    .borders(Borders::ALL)
                    .title(" Think of the last time you tidied up. How much do you agree? "),
            ),
            statement,
        );
        let current = self.answers.get(item.id);
        let lines: Vec<Line> = LIKERT
            .iter()
            .enumerate()
            .map(|(k, label)| {
                let v = k as u8 + 1;
                let text = format!("  {v}  {label}");
                if current == Some(v) {
                    Line::from(Span::styled(format!("{text}  ✓"), theme.selected()))
                } else {
                    Line::from(text)
                }
            })
            .collect();
        f.render_widget(
            Paragraph::new(lines),
            choices.inner(ratatui::layout::Margin::new(1, 1)),
        );
        let note = match (self.pos > 0 || current.is_some(), self.answers.complete()) {
            (true, true) => "Press 1–5 to answer; ← goes back to change an answer.",
            (true, false) => "Press 1–5 to answer; ← goes back. Tab: show me your room instead.",
            (false, _) => {
                "Press 1–5 to answer, or Tab to show me how you arrange your room instead."
            }
        };
        f.render_widget(Paragraph::new(Span::styled(note, theme.dim())), foot);
    }

    fn help(&self) -> Vec<KeyHelp> {
        vec![
            ("1–5", "answer"),
            ("←/Bksp", "back"),
            ("→", "next"),
            ("Tab", "show me"),
            ("q", "quit (answers kept)"),
        ]
    }

    fn title(&self) -> &'static str {
        "questionnaire"
    }
}
