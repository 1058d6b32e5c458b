//! The profile: the four weights as bars, and in plain words.

use super::component::{Action, Component, Context, KeyHelp};
use crate::constructs::{Construct, Weights};
use crossterm::event::{KeyCode, KeyEvent};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Margin, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph, Wrap};

/// The profile screen (the weights themselves are the app's: [`Context::weights`]).
#[derive(Debug, Clone, Default)]
pub struct ProfileScreen {
    status: Option<String>,
}

impl Component for ProfileScreen {
    fn on_key(&mut self, key: KeyEvent, cx: &Context) -> Action {
        match key.code {
            KeyCode::Enter => {
                if cx.weights.is_none() {
                    self.status = Some("No weights yet: answer the questionnaire first.".into());
                    return Action::None;
                }
                Action::ChooseRoom
            }
            KeyCode::Left | KeyCode::Backspace => Action::ReviewAnswers,
            KeyCode::Char('q') => Action::Quit,
            _ => Action::None,
        }
    }

    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context) {
        let theme = cx.theme;
        let [bars, words, next] = Layout::vertical([
            Constraint::Length(7),
            Constraint::Length(4),
            Constraint::Min(1),
        ])
        .areas(area);
        let who = cx.user.unwrap_or("you");
        let block = Block::default()
            .borders(Borders::ALL)
            .title(format!(" What matters to {who} "));
        let Some(w) = cx.weights else {
            f.render_widget(
                Paragraph::new("No weights yet: answer all 12 statements first (← goes back).")
                    .block(block),
                bars,
            );
            return;
        };
        let inner_w = bars.width.saturating_sub(2) as usize;
        let bar_w = inner_w.saturating_sub(28 + 7 + 2).max(1);
        let top = w.dominant();
        let lines: Vec<Line> = Construct::ALL
            .iter()
            .map(|&c| {
                let v = w.get(c);
                let n = (v * bar_w as f64 * 2.0).round() as usize; // a weight of 0.5 fills the bar
                let style = if c == top {
                    theme.accent()
                } else {
                    Style::new()
                };
                Line::from(vec![
                    Span::styled(format!(" {:<28}", c.title()), style),
                    Span::raw(format!("{v:>5.2}  ")),
                    Span::styled("█".repeat(n.min(bar_w)), style),
                ])
            })
            .collect();
        let mut text = vec![Line::from("")];
        text.extend(lines);
        f.render_widget(Paragraph::new(text).block(block), bars);
        f.render_widget(
            Paragraph::new(Span::styled(plain_words(&w), theme.accent())).wrap(Wrap { trim: true }),
            words.inner(Margin::new(1, 1)),
        );
        let then = if cx.scene_fixed {
            "Enter: plan the room."
        } else {
            "Enter: choose a room."
        };
        let mut foot = vec![Line::from(then)];
        if let Some(s) = &self.status {
            foot.push(Line::from(s.as_str()));
        }
        f.render_widget(Paragraph::new(foot), next.inner(Margin::new(1, 0)));
    }

    fn help(&self) -> Vec<KeyHelp> {
        vec![("Enter", "continue"), ("←", "answers"), ("q", "quit")]
    }

    fn title(&self) -> &'static str {
        "profile"
    }

    fn status(&self) -> Option<&str> {
        self.status.as_deref()
    }
}

/// The profile in plain words: "You put habitual convenience first, then spatial
/// practicality; commonsense appropriateness matters least to you."
pub fn plain_words(w: &Weights) -> String {
    const TIE: f64 = 0.01;
    let mut cs = Construct::ALL;
    cs.sort_by(|a, b| w.get(*b).total_cmp(&w.get(*a)));
    let v = |c: Construct| w.get(c);
    if v(cs[0]) - v(cs[3]) < TIE {
        return "You weigh all four about equally.".into();
    }
    let (top, rest) = if v(cs[0]) - v(cs[1]) < TIE {
        (
            format!("You put {} and {} first", cs[0].title(), cs[1].title()),
            2,
        )
    } else {
        (
            format!("You put {} first, then {}", cs[0].title(), cs[1].title()),
            2,
        )
    };
    let least = if v(cs[2]) - v(cs[3]) < TIE && rest <= 2 && v(cs[1]) - v(cs[2]) >= TIE {
        format!(
            "{} and {} matter least to you",
            cs[2].title(),
            cs[3].title()
        )
    } else {
        format!("{} matters least to you", cs[3].title())
    };
    format!("{top}; {least}.")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_words_orders_constructs() {
        let w = Weights::new([0.3, 0.4, 0.2, 0.1]).unwrap();
        assert_eq!(
            plain_words(&w),
            "You put habitual convenience first, then spatial practicality; commonsense appropriateness matters least to you."
        );
        assert_eq!(
            plain_words(&Weights::uniform()),
            "You weigh all four about equally."
        );
        let w = Weights::new([0.35, 0.35, 0.15, 0.15]).unwrap();
        assert_eq!(
            plain_words(&w),
            "You put spatial practicality and habitual convenience first; semantic coherence and commonsense appropriateness matter least to you."
        );
    }
}
