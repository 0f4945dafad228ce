// The "chess" application (applications.h; thesis §6.5.2, Fig. 6.5 c/e, the chess tutor): a
// FEN position on a board, relevance 1 for a chosen piece and for the pieces in its relation
// (those threatening it or those covering it, chess.h), 0 for every other piece. Fields:
//   "fen": FEN (all six fields)       the position (default: the start position)
//   "square": "e3"                    the chosen piece's square (must hold a piece)
//   "relation": "threatening" | "covering"
//   "board_relevance": r              the board's squares, one object drawn first (default 1: sharp)
// The board fills the frame's shorter side less a margin; the pieces are the Unicode chess
// symbols of DejaVu Sans (text_layer.h): a white piece is the filled symbol in white under the
// outline symbol in black, a black piece the filled symbol in black.
#include "core/error.h"
#include "reference/sdof/app_drawing.h"
#include "reference/sdof/applications.h"
#include "reference/sdof/chess.h"

#include <algorithm>

namespace fcv::sdof {

namespace chess_detail {

constexpr double kMarginFraction = 0.04;    // of the frame's shorter side, around the board
constexpr double kGlyphFraction = 0.86;     // a piece's font size as a fraction of the square
constexpr draw::Rgba kLightSquare{0.93f, 0.86f, 0.72f, 1.0f}, kDarkSquare{0.62f, 0.45f, 0.31f, 1.0f};
constexpr draw::Rgba kWhiteFill{0.98f, 0.98f, 0.96f, 1.0f}, kInk{0.05f, 0.05f, 0.05f, 1.0f};

struct BoardLayout {
  int x0 = 0, y0 = 0, square = 0;  // frame pixels of a8's top-left corner; the square's side
  // the top-left corner of a square (rank 8 at the top)
  int left(chess::Square s) const { return x0 + chess::file_of(s) * square; }
  int top(chess::Square s) const { return y0 + (7 - chess::rank_of(s)) * square; }
};

Object board_object(const BoardLayout& b, double relevance, int width, int height) {
  const draw::PixelBox box = draw::pixel_box(b.x0, b.y0, b.x0 + 8 * b.square, b.y0 + 8 * b.square, width, height);
  draw::Layer layer(box);
  for (chess::Square s = 0; s < 64; ++s) {
    draw::Mask m(box);
    draw::cover_convex(m, draw2d::box(b.left(s), b.top(s), b.left(s) + b.square, b.top(s) + b.square));
    const bool light = (chess::file_of(s) + chess::rank_of(s)) % 2 == 1;  // a1 is dark
    draw::paint(layer, m, light ? kLightSquare : kDarkSquare);
  }
  Object board = draw::make_object("board", relevance, std::move(layer));
  board.background = true;  // the pieces, blurred or sharp, stand on it
  return board;
}

Object piece_object(const chess::Piece& piece, chess::Square s, const BoardLayout& b, double relevance, int width, int height) {
  const int font_size = std::max(1, int(kGlyphFraction * b.square));
  const bool white = piece.colour == chess::Colour::White;
  const TextLayer fill = render_text_layer(chess::symbol_utf8(piece, true), font_size, white ? kWhiteFill : kInk);
  // both symbols of a piece share the font's advance and baseline: centre the filled one's box
  const int pen_x = b.left(s) + (b.square - fill.layer.width) / 2 - fill.dx;
  const int pen_y = b.top(s) + (b.square - fill.layer.height) / 2 - fill.dy;
  draw::PixelBox box = draw::text_box(fill, pen_x, pen_y, width, height);
  TextLayer outline;
  if (white) {
    outline = render_text_layer(chess::symbol_utf8(piece, false), font_size, kInk);
    box = draw::united(box, draw::text_box(outline, pen_x, pen_y, width, height));
  }
  draw::Layer layer(box);
  draw::paint_text(layer, fill, pen_x, pen_y);
  if (white) draw::paint_text(layer, outline, pen_x, pen_y);
  return draw::make_object(std::string(1, chess::fen_letter(piece)) + " " + chess::square_name(s), relevance, std::move(layer));
}

Frame build_chess(const Scene& scene, int /*threads*/) {
  const JsonFields f = scene.fields();
  const std::string fen = f.string("fen", std::string(chess::kStartFen));
  const chess::Position position = chess::parse_fen(fen, f.file() + ": " + f.field("fen"));
  const std::string square_name = f.string("square");
  const auto square = chess::parse_square(square_name);
  if (!square) f.fail("square", "expected a square a1..h8, got \"" + square_name + "\"");
  if (!position.board[std::size_t(*square)]) f.fail("square", "no piece on " + square_name + " in the FEN");
  const std::string relation_name = f.choice("relation", {"threatening", "covering"});
  const chess::Relation relation = relation_name == "threatening" ? chess::Relation::Threatening : chess::Relation::Covering;
  const double board_relevance = f.number("board_relevance", 1.0, 0.0, 1.0);

  const std::vector<chess::Square> related = chess::related_pieces(position, *square, relation);
  Frame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  const int side = std::min(frame.width, frame.height);
  BoardLayout b;
  b.square = std::max(1, int((side - 2 * kMarginFraction * side) / 8));
  b.x0 = (frame.width - 8 * b.square) / 2;
  b.y0 = (frame.height - 8 * b.square) / 2;
  frame.objects.push_back(board_object(b, board_relevance, frame.width, frame.height));
  for (chess::Square s = 0; s < 64; ++s) {
    const auto& piece = position.board[std::size_t(s)];
    if (!piece) continue;
    const bool relevant = s == *square || std::find(related.begin(), related.end(), s) != related.end();
    frame.objects.push_back(piece_object(*piece, s, b, relevant ? 1.0 : 0.0, frame.width, frame.height));
  }
  return frame;
}

}  // namespace chess_detail

FCV_SDOF_APPLICATION(chess, "chess", chess_detail::build_chess);

}  // namespace fcv::sdof
