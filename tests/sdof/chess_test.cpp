// The chess tutor's rules (reference/sdof/chess.h): FEN fields parsed, attacker sets checked
// by hand on known positions (the start position, a blocked rook, the thesis' knight on e3
// with a pin and a blocked queen), and unreadable FENs naming the field.
#include "reference/sdof/chess.h"
#include "tests/common/input_error.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace fcv::test::sdof_chess {

using namespace fcv::sdof::chess;

Square sq(const char* name) { return *parse_square(name); }
std::vector<Square> squares(std::initializer_list<const char*> names) {
  std::vector<Square> out;
  for (const char* n : names) out.push_back(sq(n));
  std::sort(out.begin(), out.end());
  return out;
}

constexpr const char* kKnightE3 = kKnightOnE3Fen;  // chess.h: the thesis' knight on e3

TEST(SdofChess, SquareNames) {
  EXPECT_EQ(sq("a1"), 0);
  EXPECT_EQ(sq("h1"), 7);
  EXPECT_EQ(sq("e3"), 20);
  EXPECT_EQ(sq("h8"), 63);
  EXPECT_EQ(square_name(20), "e3");
  EXPECT_FALSE(parse_square("i1"));
  EXPECT_FALSE(parse_square("a9"));
  EXPECT_FALSE(parse_square("e"));
}

TEST(SdofChess, StartPositionFields) {
  const Position p = parse_fen(kStartFen, "t");
  EXPECT_EQ(p.side_to_move, Colour::White);
  EXPECT_EQ(p.castling, (Castling{true, true, true, true}));
  EXPECT_FALSE(p.en_passant);
  EXPECT_EQ(p.halfmove_clock, 0);
  EXPECT_EQ(p.fullmove_number, 1);
  EXPECT_EQ(p.board[std::size_t(sq("e1"))], (Piece{Kind::King, Colour::White}));
  EXPECT_EQ(p.board[std::size_t(sq("d8"))], (Piece{Kind::Queen, Colour::Black}));
  EXPECT_EQ(p.board[std::size_t(sq("g1"))], (Piece{Kind::Knight, Colour::White}));
  int pieces = 0;
  for (const auto& s : p.board) pieces += s.has_value();
  EXPECT_EQ(pieces, 32);
}

TEST(SdofChess, StartPositionAttacks) {
  const Position p = parse_fen(kStartFen, "t");
  // rank 1: b1 (rook a1), c1 (queen), d1 (king), e1 (queen), f1 (king), g1 (rook h1); a1, h1 none.
  // rank 2: every square (a2 rook, b2 bishop c1, c2 queen, d2 knight b1 and others, ...).
  // rank 3: every square (pawns, knights). Nothing beyond: 6 + 8 + 8 = 22.
  std::vector<Square> expected = squares({"b1", "c1", "d1", "e1", "f1", "g1"});
  for (int f = 0; f < 8; ++f) expected.push_back(f + 8), expected.push_back(f + 16);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(attacked_squares(p, Colour::White), expected);
  EXPECT_EQ(attackers(p, sq("e2"), Colour::White), squares({"d1", "e1", "f1", "g1"}));
  EXPECT_EQ(attackers(p, sq("f3"), Colour::White), squares({"e2", "g2", "g1"}));
  EXPECT_EQ(attackers(p, sq("a3"), Colour::White), squares({"b2", "b1"}));
  EXPECT_TRUE(attackers(p, sq("e4"), Colour::White).empty());
  // black mirrors white: f6 by e7, g7 and the knight g8
  EXPECT_EQ(attackers(p, sq("f6"), Colour::Black), squares({"e7", "g7", "g8"}));
  EXPECT_EQ(attacked_squares(p, Colour::Black).size(), 22u);
}

TEST(SdofChess, SlidersStopAtTheFirstPiece) {
  // black rook e4, white bishop e2 between it and the white king e1; white rook a4 on the rank
  const Position p = parse_fen("4k3/8/8/8/R3r3/8/4B3/4K3 b - - 3 40", "t");
  EXPECT_EQ(attackers(p, sq("e2"), Colour::Black), squares({"e4"}));
  EXPECT_TRUE(attackers(p, sq("e1"), Colour::Black).empty());  // blocked by the bishop
  EXPECT_EQ(attackers(p, sq("e4"), Colour::White), squares({"a4"}));
  EXPECT_TRUE(attackers(p, sq("f4"), Colour::White).empty());  // the rook e4 blocks a4
  EXPECT_EQ(attackers(p, sq("h4"), Colour::Black), squares({"e4"}));
  EXPECT_EQ(attackers(p, sq("a4"), Colour::Black), squares({"e4"}));  // up to and including the first piece
  EXPECT_EQ(p.halfmove_clock, 3);
  EXPECT_EQ(p.fullmove_number, 40);
  EXPECT_EQ(p.side_to_move, Colour::Black);
}

TEST(SdofChess, KnightOnE3ThreatenedAndCovered) {
  const Position p = parse_fen(kKnightE3, "t");
  EXPECT_EQ(related_pieces(p, sq("e3"), Relation::Threatening), squares({"e8", "b6", "d5", "f4"}));
  EXPECT_EQ(related_pieces(p, sq("e3"), Relation::Covering), squares({"d2", "f2", "e1"}));
  // the pinned knight still attacks: from e3 it reaches c2, c4, d1, d5, f1, f5, g2 and g4
  EXPECT_EQ(attackers(p, sq("g2"), Colour::White), squares({"g1", "e3"}));
  EXPECT_TRUE(related_pieces(p, sq("e4"), Relation::Covering).empty());  // an empty square
}

TEST(SdofChess, PawnsAttackForwardDiagonally) {
  const Position p = parse_fen("4k3/8/8/3p4/4P3/8/8/4K3 w - - 0 1", "t");
  EXPECT_EQ(attackers(p, sq("d5"), Colour::White), squares({"e4"}));
  EXPECT_EQ(attackers(p, sq("e4"), Colour::Black), squares({"d5"}));
  EXPECT_TRUE(attackers(p, sq("e5"), Colour::White).empty());  // straight ahead is a move, not an attack
  EXPECT_TRUE(attackers(p, sq("d3"), Colour::White).empty());  // not backwards
}

TEST(SdofChess, EnPassantAndCastlingFields) {
  const Position p = parse_fen("r3k2r/pppp1ppp/8/8/4pP2/8/PPPPP1PP/R3K2R b Kq f3 0 12", "t");
  ASSERT_TRUE(p.en_passant);
  EXPECT_EQ(square_name(*p.en_passant), "f3");
  EXPECT_EQ(p.castling, (Castling{true, false, false, true}));
  const Position q = parse_fen("4k3/8/8/3pP3/8/8/8/4K3 w - d6 0 2", "t");
  EXPECT_EQ(square_name(*q.en_passant), "d6");
  EXPECT_EQ(q.castling, Castling{});
}

TEST(SdofChess, Symbols) {
  EXPECT_EQ(symbol_utf8({Kind::King, Colour::White}), "\u2654");
  EXPECT_EQ(symbol_utf8({Kind::Pawn, Colour::White}), "\u2659");
  EXPECT_EQ(symbol_utf8({Kind::Knight, Colour::Black}), "\u265E");
  EXPECT_EQ(symbol_utf8({Kind::Queen, Colour::White}, true), "\u265B");
  EXPECT_EQ(fen_letter({Kind::Knight, Colour::White}), 'N');
  EXPECT_EQ(fen_letter({Kind::Bishop, Colour::Black}), 'b');
}

TEST(SdofChess, UnreadableFenNamesTheField) {
  auto err = [](const std::string& fen) { return input_error([&] { parse_fen(fen, "scene.json: fen"); }); };
  EXPECT_NE(err("rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq -").find("6 fields"), std::string::npos);
  std::string e = err("rnbqkbnr/pppppppp/9/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1");
  EXPECT_NE(e.find("scene.json: fen: FEN field 1 (piece placement)"), std::string::npos) << e;
  e = err("rnbqkbnr/pppppppp/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1");  // 7 ranks
  EXPECT_NE(e.find("FEN field 1"), std::string::npos) << e;
  e = err("rnbqkbnr/ppppxppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1");
  EXPECT_NE(e.find("found 'x'"), std::string::npos) << e;
  e = err("rnbq1bnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 1");  // no black king
  EXPECT_NE(e.find("black king"), std::string::npos) << e;
  e = err("rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR x KQkq - 0 1");
  EXPECT_NE(e.find("FEN field 2 (side to move)"), std::string::npos) << e;
  e = err("rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w QK - 0 1");
  EXPECT_NE(e.find("FEN field 3 (castling)"), std::string::npos) << e;
  e = err("rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq e3 0 1");  // white to move: rank 6
  EXPECT_NE(e.find("FEN field 4 (en passant)"), std::string::npos) << e;
  e = err("rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - -1 1");
  EXPECT_NE(e.find("FEN field 5 (halfmove clock)"), std::string::npos) << e;
  e = err("rnbqkbnr/pppppppp/8/8/8/8/PPPPPPPP/RNBQKBNR w KQkq - 0 0");
  EXPECT_NE(e.find("FEN field 6 (fullmove number)"), std::string::npos) << e;
}

}  // namespace fcv::test::sdof_chess
